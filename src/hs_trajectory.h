/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// Trajectories for offline analysis (LAMMPS-free): LAMMPS text dumps and plain tables of
// tracked particles.
//
// LAMMPS dump (dump custom/atom, text; or dump custom binary, format revision 2, recognised by
// its first bytes): per frame ITEM: TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS
// (orthogonal) and ATOMS with columns id and positions: xu yu zu (unwrapped), or x y z with
// optional ix iy iz image flags, or xs ys zs (scaled, with image flags if present); optional
// radius (or diameter) and type.
// Table: whitespace-separated rows "id frame x y [z] [radius]"; a first line "# id frame x y
// radius" (any order, any subset containing id, frame, x, y) names the columns; lines starting
// with # are comments. Frames are numbered by their frame column, in increasing order.
//
// Every frame must hold the same particles (by id; within a frame any order, sorted here);
// frames must come in increasing time. Violations are errors naming the frame and the id.

#ifndef HS_TRAJECTORY_H
#define HS_TRAJECTORY_H

#include <istream>
#include <string>
#include <vector>

namespace HardSphere {

struct Trajectory {
  int n = 0, nframes = 0, dim = 3;
  std::vector<long long> ids;     // sorted
  std::vector<double> time;       // per frame: timestep (dump) or frame number (table)
  std::vector<double> pos;        // nframes x n x 3, unwrapped
  std::vector<double> wrapped;    // nframes x n x 3, inside the box (as dumped when x y z are)
  std::vector<double> radius;     // n (1 if absent)
  std::vector<int> type;          // n (1 if absent)
  bool has_radius = false;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool periodic[3] = {false, false, false};
};

// Both return false and set err on bad input.
bool read_lammps_dump(std::istream &in, Trajectory &t, std::string &err);
bool read_table(std::istream &in, Trajectory &t, std::string &err);

// Keep frames first .. first + count - 1 (count < 0: to the end), dropping a start-up transient
// or taking a window; false with err when no frame would remain.
bool select_frames(Trajectory &t, int first, int count, std::string &err);

}    // namespace HardSphere

#endif
