/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_trajectory.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

namespace HardSphere {

namespace {

  std::vector<std::string> split(const std::string &s)
  {
    std::istringstream is(s);
    std::vector<std::string> w;
    std::string x;
    while (is >> x) w.push_back(x);
    return w;
  }

  bool to_double(const std::string &s, double &v)
  {
    char *end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return end && *end == '\0' && !s.empty();
  }

  // append one frame (rows of id, x, y, z, radius, type) to t, checking the particle set
  bool add_frame(Trajectory &t, double time, std::vector<long long> &id, std::vector<double> &xyz,
                 std::vector<double> &wrp, std::vector<double> &rad, std::vector<int> &typ,
                 std::string &err)
  {
    const int n = static_cast<int>(id.size());
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return id[a] < id[b];
    });
    for (int k = 1; k < n; k++)
      if (id[order[k]] == id[order[k - 1]]) {
        err = "frame at time " + std::to_string(time) + ": atom id " +
            std::to_string(id[order[k]]) + " appears twice";
        return false;
      }
    if (t.nframes == 0) {
      t.n = n;
      t.ids.resize(n);
      t.radius.resize(n);
      t.type.resize(n);
      for (int k = 0; k < n; k++) {
        t.ids[k] = id[order[k]];
        t.radius[k] = rad[order[k]];
        t.type[k] = typ[order[k]];
      }
    } else {
      if (time <= t.time.back()) {
        err = "frames out of order: time " + std::to_string(time) + " after " +
            std::to_string(t.time.back());
        return false;
      }
      if (n != t.n) {
        err = "frame at time " + std::to_string(time) + " has " + std::to_string(n) +
            " particles, the first frame " + std::to_string(t.n) +
            " (every frame must hold the same particles)";
        return false;
      }
      for (int k = 0; k < n; k++)
        if (id[order[k]] != t.ids[k]) {
          err = "frame at time " + std::to_string(time) + ": particle " + std::to_string(t.ids[k]) +
              " of the first frame is missing";
          return false;
        }
    }
    for (int k = 0; k < n; k++)
      for (int a = 0; a < 3; a++) {
        t.pos.push_back(xyz[3 * order[k] + a]);
        t.wrapped.push_back(wrp[3 * order[k] + a]);
      }
    t.time.push_back(time);
    t.nframes++;
    return true;
  }

}    // namespace

bool read_lammps_dump(std::istream &in, Trajectory &t, std::string &err)
{
  t = Trajectory();
  std::string line;
  int lineno = 0;
  auto next = [&](std::string &l) {
    lineno++;
    return static_cast<bool>(std::getline(in, l));
  };
  while (next(line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) != 0) {
      if (split(line).empty()) continue;
      err = "line " + std::to_string(lineno) + ": expected ITEM: TIMESTEP";
      return false;
    }
    double time;
    if (!next(line) || !to_double(split(line).empty() ? "" : split(line)[0], time)) {
      err = "line " + std::to_string(lineno) + ": bad timestep";
      return false;
    }
    if (!next(line) || line.rfind("ITEM: NUMBER OF ATOMS", 0) != 0 || !next(line)) {
      err = "line " + std::to_string(lineno) + ": expected ITEM: NUMBER OF ATOMS";
      return false;
    }
    const long natoms = std::atol(line.c_str());
    if (!next(line) || line.rfind("ITEM: BOX BOUNDS", 0) != 0) {
      err = "line " + std::to_string(lineno) + ": expected ITEM: BOX BOUNDS";
      return false;
    }
    const auto bw = split(line);
    if (line.find("xy") != std::string::npos) {
      err = "line " + std::to_string(lineno) + ": triclinic boxes are not supported";
      return false;
    }
    double lo[3], hi[3];
    for (int a = 0; a < 3; a++) {
      if (!next(line)) {
        err = "truncated box bounds";
        return false;
      }
      const auto w = split(line);
      if (w.size() < 2 || !to_double(w[0], lo[a]) || !to_double(w[1], hi[a])) {
        err = "line " + std::to_string(lineno) + ": bad box bounds";
        return false;
      }
      t.periodic[a] = bw.size() > 3 + static_cast<size_t>(a) && bw[3 + a] == "pp";
    }
    if (!next(line) || line.rfind("ITEM: ATOMS", 0) != 0) {
      err = "line " + std::to_string(lineno) + ": expected ITEM: ATOMS";
      return false;
    }
    const auto cols = split(line.substr(11));
    std::map<std::string, int> c;
    for (size_t k = 0; k < cols.size(); k++) c[cols[k]] = static_cast<int>(k);
    auto has = [&](const char *s) {
      return c.count(s) > 0;
    };
    int mode;    // 0 unwrapped, 1 wrapped (+image), 2 scaled (+image)
    if (has("xu") && has("yu") && has("zu"))
      mode = 0;
    else if (has("x") && has("y") && has("z"))
      mode = 1;
    else if (has("xs") && has("ys") && has("zs"))
      mode = 2;
    else {
      err = "dump needs columns xu yu zu, x y z or xs ys zs";
      return false;
    }
    if (!has("id")) {
      err = "dump needs an id column";
      return false;
    }
    const char *names[3][3] = {{"xu", "yu", "zu"}, {"x", "y", "z"}, {"xs", "ys", "zs"}};
    const bool images = has("ix") && has("iy") && has("iz");
    const int crad = has("radius") ? c["radius"] : -1, cdia = has("diameter") ? c["diameter"] : -1;
    if (crad >= 0 || cdia >= 0) t.has_radius = true;
    std::vector<long long> id;
    std::vector<double> xyz, wrp, rad;
    std::vector<int> typ;
    for (long k = 0; k < natoms; k++) {
      if (!next(line)) {
        err = "truncated frame at timestep " + std::to_string((long long) time);
        return false;
      }
      const auto w = split(line);
      if (w.size() < cols.size()) {
        err = "line " + std::to_string(lineno) + ": too few columns";
        return false;
      }
      id.push_back(std::atoll(w[c["id"]].c_str()));
      for (int a = 0; a < 3; a++) {
        double v;
        if (!to_double(w[c[names[mode][a]]], v)) {
          err = "line " + std::to_string(lineno) + ": bad coordinate";
          return false;
        }
        const double L = hi[a] - lo[a];
        if (mode == 2) v = lo[a] + v * L;
        double wv = v;
        if (mode == 0 && t.periodic[a]) wv = v - L * std::floor((v - lo[a]) / L);
        wrp.push_back(wv);
        if (mode > 0 && images) {
          const char *im[3] = {"ix", "iy", "iz"};
          v += std::atof(w[c[im[a]]].c_str()) * L;
        }
        xyz.push_back(v);
      }
      double r = 1.0;
      if (crad >= 0) r = std::atof(w[crad].c_str());
      if (cdia >= 0) r = 0.5 * std::atof(w[cdia].c_str());
      rad.push_back(r);
      typ.push_back(has("type") ? std::atoi(w[c["type"]].c_str()) : 1);
    }
    if (t.nframes == 0)
      for (int a = 0; a < 3; a++) {
        t.lo[a] = lo[a];
        t.hi[a] = hi[a];
      }
    if (!add_frame(t, time, id, xyz, wrp, rad, typ, err)) return false;
  }
  if (t.nframes == 0) {
    err = "no frames";
    return false;
  }
  return true;
}

bool read_table(std::istream &in, Trajectory &t, std::string &err)
{
  t = Trajectory();
  std::vector<std::string> cols = {"id", "frame", "x", "y"};
  std::string line;
  int lineno = 0;
  bool first = true;
  std::vector<long long> id;
  std::vector<double> xyz, rad;
  std::vector<int> typ;
  double frame = 0.0;
  bool have = false;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  std::map<std::string, int> c;
  auto index = [&]() {
    c.clear();
    for (size_t k = 0; k < cols.size(); k++) c[cols[k]] = static_cast<int>(k);
  };
  index();
  while (std::getline(in, line)) {
    lineno++;
    auto w = split(line);
    if (w.empty()) continue;
    if (w[0][0] == '#') {
      if (first) {
        w[0] = w[0].substr(1);
        if (w[0].empty()) w.erase(w.begin());
        if (std::find(w.begin(), w.end(), "id") != w.end()) {
          cols = w;
          index();
          for (const char *need : {"id", "frame", "x", "y"})
            if (!c.count(need)) {
              err = std::string("table header lacks column ") + need;
              return false;
            }
        }
      }
      continue;
    }
    first = false;
    if (w.size() < cols.size()) {
      err = "line " + std::to_string(lineno) + ": expected " + std::to_string(cols.size()) +
          " columns";
      return false;
    }
    double f;
    if (!to_double(w[c["frame"]], f)) {
      err = "line " + std::to_string(lineno) + ": bad frame number";
      return false;
    }
    if (have && f != frame) {
      if (!add_frame(t, frame, id, xyz, xyz, rad, typ, err)) return false;
      id.clear();
      xyz.clear();
      rad.clear();
      typ.clear();
    }
    frame = f;
    have = true;
    id.push_back(std::atoll(w[c["id"]].c_str()));
    double p[3] = {0, 0, 0};
    for (int a = 0; a < 3; a++) {
      const char *nm[3] = {"x", "y", "z"};
      if (!c.count(nm[a])) continue;
      if (!to_double(w[c[nm[a]]], p[a])) {
        err = "line " + std::to_string(lineno) + ": bad coordinate";
        return false;
      }
    }
    for (int a = 0; a < 3; a++) {
      xyz.push_back(p[a]);
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
    rad.push_back(c.count("radius") ? std::atof(w[c["radius"]].c_str()) : 1.0);
    typ.push_back(c.count("type") ? std::atoi(w[c["type"]].c_str()) : 1);
  }
  if (have && !add_frame(t, frame, id, xyz, xyz, rad, typ, err)) return false;
  if (t.nframes == 0) {
    err = "no frames";
    return false;
  }
  t.has_radius = c.count("radius") > 0;
  t.dim = c.count("z") ? 3 : 2;
  for (int a = 0; a < 3; a++) {
    t.lo[a] = lo[a];
    t.hi[a] = hi[a];
  }
  return true;
}

}    // namespace HardSphere
