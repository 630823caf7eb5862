/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(hardsphere,PairHardsphere);
// clang-format on
#else

#ifndef LMP_PAIR_HARDSPHERE_H
#define LMP_PAIR_HARDSPHERE_H

#include "pair.h"

#include <array>
#include <map>
#include <string>
#include <utility>

namespace HardSphere {
struct CoeffTable;
}

namespace LAMMPS_NS {

class PairHardsphere : public Pair {
 public:
  PairHardsphere(class LAMMPS *);
  ~PairHardsphere() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_data(FILE *) override;
  void write_data_all(FILE *) override;
  void *extract(const char *, int &) override;

  // restitution table for the collision engine, valid after init()
  const HardSphere::CoeffTable &table() const { return *table_; }
  double max_radius() const { return maxrad_all; }

 protected:
  static constexpr int NFILE = 5;    // values per parameter file entry: e_n e_t mu roll twist
  double **e_n, **e_t;
  double **mu;                // Coulomb friction coefficient (infinity: none given, no cap)
  double **roll, **twist;     // rolling and twisting resistance coefficients (0: none)
  int restart_version = 0;    // of the restart file being read
  double *maxrad;             // per type maximum radius (atoms, fix pour/deposit)
  double maxrad_all;
  HardSphere::CoeffTable *table_;

  virtual void allocate();
  void read_file(const char *file, int narg, char **names);
  static void
  read_entries(class LAMMPS *, const char *file,
               std::map<std::pair<std::string, std::string>, std::array<double, NFILE>> &entries,
               std::string &errmsg);

 public:
  // e_n, e_t and (when the file gives it, and mu is not null) the friction coefficient and
  // (when not null; 0 when the file has none) the rolling and twisting resistance of a
  // material pair from a parameter file (read on rank 0, errors on all ranks)
  static bool lookup(class LAMMPS *, const char *file, const std::string &m1, const std::string &m2,
                     double &en, double &et, double *mu = nullptr, double *roll = nullptr,
                     double *twist = nullptr);
};

}    // namespace LAMMPS_NS

#endif
#endif
