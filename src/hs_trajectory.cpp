/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

#include "hs_trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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
    return end && *end == '\0' && !s.empty() && std::isfinite(v);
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

  // which dump columns hold what (text and binary dumps alike)
  struct Columns {
    int mode = 0;    // 0 unwrapped, 1 wrapped (+image), 2 scaled (+image)
    bool images = false;
    int id = -1, pos[3] = {-1, -1, -1}, im[3] = {-1, -1, -1}, rad = -1, dia = -1, type = -1;
  };

  bool map_columns(const std::vector<std::string> &cols, Columns &m, std::string &err)
  {
    std::map<std::string, int> c;
    for (size_t k = 0; k < cols.size(); k++) c[cols[k]] = static_cast<int>(k);
    auto has = [&](const char *s) {
      return c.count(s) > 0;
    };
    if (has("xu") && has("yu") && has("zu"))
      m.mode = 0;
    else if (has("x") && has("y") && has("z"))
      m.mode = 1;
    else if (has("xs") && has("ys") && has("zs"))
      m.mode = 2;
    else {
      err = "dump needs columns xu yu zu, x y z or xs ys zs";
      return false;
    }
    if (!has("id")) {
      err = "dump needs an id column";
      return false;
    }
    const char *names[3][3] = {{"xu", "yu", "zu"}, {"x", "y", "z"}, {"xs", "ys", "zs"}};
    const char *im[3] = {"ix", "iy", "iz"};
    m.images = has("ix") && has("iy") && has("iz");
    m.id = c["id"];
    for (int a = 0; a < 3; a++) {
      m.pos[a] = c[names[m.mode][a]];
      if (m.images) m.im[a] = c[im[a]];
    }
    m.rad = has("radius") ? c["radius"] : -1;
    m.dia = has("diameter") ? c["diameter"] : -1;
    m.type = has("type") ? c["type"] : -1;
    return true;
  }

  // box bounds: finite, lo < hi in each dimension
  bool box_ok(const double *lo, const double *hi, std::string &err)
  {
    for (int a = 0; a < 3; a++)
      if (!std::isfinite(lo[a]) || !std::isfinite(hi[a]) || !(lo[a] < hi[a])) {
        char buf[200];
        std::snprintf(buf, sizeof(buf), "box bounds %clo = %g, %chi = %g: lo must be less than hi",
                      "xyz"[a], lo[a], "xyz"[a], hi[a]);
        err = buf;
        return false;
      }
    return true;
  }

  // One row of a frame: val(k, v) gives column k's value (false if it is not a number).
  template <class Val>
  bool take_row(const Columns &m, const Val &val, const double *lo, const double *hi,
                const bool *periodic, std::vector<long long> &id, std::vector<double> &xyz,
                std::vector<double> &wrp, std::vector<double> &rad, std::vector<int> &typ)
  {
    double v;
    if (!val(m.id, v) || !std::isfinite(v)) return false;
    id.push_back(std::llround(v));
    for (int a = 0; a < 3; a++) {
      if (!val(m.pos[a], v) || !std::isfinite(v)) return false;
      const double L = hi[a] - lo[a];
      if (m.mode == 2) v = lo[a] + v * L;
      double wv = v;
      if (m.mode == 0 && periodic[a]) wv = v - L * std::floor((v - lo[a]) / L);
      wrp.push_back(wv);
      double k = 0.0;
      if (m.mode > 0 && m.images && val(m.im[a], k)) v += k * L;
      xyz.push_back(v);
    }
    double r = 1.0;
    if (m.rad >= 0 && val(m.rad, v)) r = v;
    if (m.dia >= 0 && val(m.dia, v)) r = 0.5 * v;
    if (!std::isfinite(r) || r < 0.0) return false;
    rad.push_back(r);
    typ.push_back(m.type >= 0 && val(m.type, v) ? static_cast<int>(std::lround(v)) : 1);
    return true;
  }

  // LAMMPS binary dump (dump custom to a file ending in .bin, format revision 2): frames of a
  // header (magic string, endianness, revision, step, atoms, box, columns) and chunks of doubles
  bool read_binary_dump(std::istream &in, Trajectory &t, std::string &err)
  {
    auto get = [&](void *p, size_t n) {
      in.read(static_cast<char *>(p), static_cast<std::streamsize>(n));
      return static_cast<size_t>(in.gcount()) == n;
    };
    std::vector<double> buf;
    for (int frame = 0;; frame++) {
      int64_t marker;
      if (!get(&marker, 8)) {
        if (in.gcount() == 0) break;    // end of file
        err = "binary dump: truncated header of frame " + std::to_string(frame);
        return false;
      }
      const std::string where = "binary dump frame " + std::to_string(frame) + ": ";
      char magic[64];
      if (marker >= 0 || -marker > 60 || !get(magic, static_cast<size_t>(-marker)) ||
          std::string(magic, static_cast<size_t>(-marker)) != "DUMPCUSTOM") {
        err = where + "not a LAMMPS binary dump of format revision 2 or later (DUMPCUSTOM)";
        return false;
      }
      int endian, revision, triclinic, boundary[6], nfield, len;
      int64_t step, natoms;
      double box[6];
      bool ok = get(&endian, 4) && get(&revision, 4);
      if (ok && endian != 1) {
        err = where + "written with the other byte order";
        return false;
      }
      ok = ok && get(&step, 8) && get(&natoms, 8) && get(&triclinic, 4);
      if (ok && triclinic != 0) {
        err = where + "triclinic boxes are not supported";
        return false;
      }
      ok = ok && get(boundary, sizeof(boundary)) && get(box, sizeof(box)) && get(&nfield, 4);
      std::string units, cols;
      ok = ok && get(&len, 4) && len >= 0 && len < 256;
      if (ok && len > 0) {
        units.resize(len);
        ok = get(&units[0], len);
      }
      char tflag = 0;
      double time = 0.0;
      ok = ok && get(&tflag, 1) && (!tflag || get(&time, 8));
      ok = ok && get(&len, 4) && len > 0 && len < 65536;
      if (ok) {
        cols.resize(len);
        ok = get(&cols[0], len);
      }
      int nchunk = 0;
      ok = ok && get(&nchunk, 4) && nchunk >= 0 && natoms >= 0;
      if (!ok) {
        err = where + "truncated or corrupt header";
        return false;
      }
      const auto names = split(cols);
      if (static_cast<int>(names.size()) != nfield) {
        err = where + "column names do not match the " + std::to_string(nfield) + " fields";
        return false;
      }
      Columns m;
      if (!map_columns(names, m, err)) return false;
      buf.clear();
      for (int c = 0; c < nchunk; c++) {
        int nd;
        if (!get(&nd, 4) || nd < 0) {
          err = where + "truncated chunk";
          return false;
        }
        const size_t at = buf.size();
        buf.resize(at + nd);
        if (nd > 0 && !get(&buf[at], sizeof(double) * nd)) {
          err = where + "truncated chunk";
          return false;
        }
      }
      if (buf.size() != static_cast<size_t>(natoms) * nfield) {
        err = where + std::to_string(buf.size()) + " values for " + std::to_string(natoms) +
            " atoms of " + std::to_string(nfield) + " fields";
        return false;
      }
      double lo[3], hi[3];
      for (int a = 0; a < 3; a++) {
        lo[a] = box[2 * a];
        hi[a] = box[2 * a + 1];
        t.periodic[a] = boundary[2 * a] == 0;
      }
      if (!box_ok(lo, hi, err)) {
        err = where + err;
        return false;
      }
      std::vector<long long> id;
      std::vector<double> xyz, wrp, rad;
      std::vector<int> typ;
      for (int64_t k = 0; k < natoms; k++) {
        const double *row = &buf[static_cast<size_t>(k) * nfield];
        if (!take_row(
                m,
                [&](int col, double &v) {
                  v = row[col];
                  return true;
                },
                lo, hi, t.periodic, id, xyz, wrp, rad, typ)) {
          err = where + "atom row " + std::to_string(k) +
              " has an id, coordinate or radius that is not a finite number (or a negative radius)";
          return false;
        }
      }
      if (m.rad >= 0 || m.dia >= 0) t.has_radius = true;
      if (t.nframes == 0)
        for (int a = 0; a < 3; a++) {
          t.lo[a] = lo[a];
          t.hi[a] = hi[a];
        }
      if (!add_frame(t, static_cast<double>(step), id, xyz, wrp, rad, typ, err)) return false;
    }
    if (t.nframes == 0) {
      err = "no frames";
      return false;
    }
    return true;
  }

}    // namespace

bool read_lammps_dump(std::istream &in, Trajectory &t, std::string &err)
{
  t = Trajectory();
  // a binary dump starts with a negative 64-bit marker (minus the magic string's length)
  {
    char head[8];
    in.read(head, 8);
    const bool full = in.gcount() == 8;
    int64_t marker = 0;
    if (full) std::memcpy(&marker, head, 8);
    in.clear();
    in.seekg(0);
    if (full && marker < 0 && marker > -64) return read_binary_dump(in, t, err);
  }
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
    long long natoms = -1;
    {
      const auto w = split(line);
      char *end = nullptr;
      if (w.size() == 1) natoms = std::strtoll(w[0].c_str(), &end, 10);
      if (w.size() != 1 || !end || *end != '\0' || natoms < 0 || natoms > 2147483647LL) {
        err = "line " + std::to_string(lineno) + ": NUMBER OF ATOMS '" + line +
            "' must be a whole number from 0 to 2147483647";
        return false;
      }
    }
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
      if (!(lo[a] < hi[a])) {
        err = "line " + std::to_string(lineno) + ": box bounds " + "xyz"[a] + "lo = " + w[0] +
            ", " + "xyz"[a] + "hi = " + w[1] + ": lo must be less than hi";
        return false;
      }
      t.periodic[a] = bw.size() > 3 + static_cast<size_t>(a) && bw[3 + a] == "pp";
    }
    if (!next(line) || line.rfind("ITEM: ATOMS", 0) != 0) {
      err = "line " + std::to_string(lineno) + ": expected ITEM: ATOMS";
      return false;
    }
    const auto cols = split(line.substr(11));
    Columns m;
    if (!map_columns(cols, m, err)) return false;
    if (m.rad >= 0 || m.dia >= 0) t.has_radius = true;
    std::vector<long long> id;
    std::vector<double> xyz, wrp, rad;
    std::vector<int> typ;
    for (long long k = 0; k < natoms; k++) {
      if (!next(line)) {
        err = "truncated frame at timestep " + std::to_string((long long) time) +
            ": NUMBER OF ATOMS says " + std::to_string(natoms) + ", the file ends after " +
            std::to_string(k) + " atom lines";
        return false;
      }
      const auto w = split(line);
      if (w.size() < cols.size()) {
        err = "line " + std::to_string(lineno) + ": too few columns";
        return false;
      }
      const auto val = [&](int col, double &v) {
        return to_double(w[col], v);
      };
      if (!take_row(m, val, lo, hi, t.periodic, id, xyz, wrp, rad, typ)) {
        err = "line " + std::to_string(lineno) +
            ": an id, coordinate or radius is not a finite number (or a radius is negative)";
        return false;
      }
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

bool select_frames(Trajectory &t, int first, int count, std::string &err)
{
  if (first < 0 || first >= t.nframes) {
    err = "cannot skip " + std::to_string(first) + " frames of " + std::to_string(t.nframes);
    return false;
  }
  const int last = count < 0 ? t.nframes : std::min(t.nframes, first + count);
  if (last <= first) {
    err = "no frames in the window";
    return false;
  }
  const size_t per = static_cast<size_t>(t.n) * 3;
  t.pos.erase(t.pos.begin() + last * per, t.pos.end());
  t.pos.erase(t.pos.begin(), t.pos.begin() + first * per);
  t.wrapped.erase(t.wrapped.begin() + last * per, t.wrapped.end());
  t.wrapped.erase(t.wrapped.begin(), t.wrapped.begin() + first * per);
  t.time.erase(t.time.begin() + last, t.time.end());
  t.time.erase(t.time.begin(), t.time.begin() + first);
  t.nframes = last - first;
  return true;
}

}    // namespace HardSphere
