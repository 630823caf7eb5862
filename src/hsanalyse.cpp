/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// hsanalyse: the HARDSPHERE analyses on a trajectory file (LAMMPS text or binary dump, or a
// table of tracked particles with --table), with the same kernels as the LAMMPS styles.
//   hsanalyse psi6 FILE [--k N | --cutoff RC] [--plane x|y|z] [--threshold T]
//   hsanalyse psi6-atom FILE --frame F [same options]
//   hsanalyse msd FILE [--plane x|y|z] [--lags all|M] [--peak-min L] [--peak-max L]
//   hsanalyse vanhove FILE --lag L [--plane x|y|z] [--bins B]
//   hsanalyse strings FILE --lag L [--rstar R | --fraction F] [--delta D] [--plane x|y|z]
//                     [--histogram 1]
// Every analysis takes [--skip F] (drop the first F frames: a start-up transient) and
// [--frames N] (then keep at most N frames).
// Output: whitespace tables on standard output, with a # header. Lags are in frames.

#include "hs_msd.h"
#include "hs_psi6.h"
#include "hs_strings.h"
#include "hs_trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

using namespace HardSphere;

static int fail(const std::string &msg)
{
  std::fprintf(stderr, "hsanalyse: %s\n", msg.c_str());
  return 2;
}

int main(int argc, char **argv)
{
  if (argc < 3)
    return fail("usage: hsanalyse psi6|psi6-atom|msd|vanhove|strings FILE [options] "
                "(see doc/hsanalyse.md)");
  const std::string cmd = argv[1], file = argv[2];
  std::map<std::string, std::string> opt;
  bool table = false;
  for (int i = 3; i < argc; i++) {
    const std::string a = argv[i];
    if (a == "--table") {
      table = true;
      continue;
    }
    if (a.rfind("--", 0) != 0 || i + 1 >= argc) return fail("bad option " + a);
    opt[a.substr(2)] = argv[++i];
  }
  const std::vector<std::string> known = {"k",     "cutoff",   "plane", "threshold",
                                          "frame", "lags",     "lag",   "bins",
                                          "rstar", "fraction", "delta", "histogram",
                                          "peak-min", "peak-max", "skip",
                                          "frames"};
  for (const auto &o : opt)
    if (std::find(known.begin(), known.end(), o.first) == known.end())
      return fail("unknown option --" + o.first);
  std::ifstream in(file, std::ios::binary);
  if (!in) return fail("cannot open " + file);
  Trajectory t;
  std::string err;
  if (!(table ? read_table(in, t, err) : read_lammps_dump(in, t, err)))
    return fail(file + ": " + err);

  // the analysis plane: normal axis (default z); 3d for msd without --plane in 3d data
  int axis = 2;
  if (opt.count("plane")) {
    const std::string p = opt["plane"];
    if (p != "x" && p != "y" && p != "z") return fail("--plane must be x, y or z");
    axis = p[0] - 'x';
  }
  const int d0 = (axis + 1) % 3, d1 = (axis + 2) % 3;
  const int n = t.n;
  // option values: finite numbers (whole numbers where asked), named in the message otherwise
  std::string bad;
  auto num = [&](const char *k, double def, bool whole = false) {
    if (!opt.count(k)) return def;
    const std::string &s = opt[k];
    char *end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || !end || *end != '\0' || !std::isfinite(v))
      bad = "--" + std::string(k) + " " + s + " is not a finite number";
    else if (whole && (v != std::floor(v) || std::fabs(v) > 2e9))
      bad = "--" + std::string(k) + " " + s + " must be a whole number";
    return bad.empty() ? v : def;
  };
  for (const char *k :
       {"k", "frame", "lag", "bins", "histogram", "peak-min", "peak-max", "skip", "frames"})
    num(k, 0.0, true);
  for (const char *k : {"cutoff", "threshold", "rstar", "fraction", "delta"}) num(k, 0.0);
  if (opt.count("lags") && opt["lags"] != "all") num("lags", 0.0, true);
  if (!bad.empty()) return fail(bad);
  // a start-up transient dropped, or a window of frames taken, before any analysis
  if (opt.count("skip") || opt.count("frames")) {
    const int skip = static_cast<int>(num("skip", 0, true));
    const int count = static_cast<int>(num("frames", -1, true));
    if (skip < 0) return fail("--skip " + opt["skip"] + " must be >= 0 frames");
    if (opt.count("frames") && count < 1) return fail("--frames " + opt["frames"] + " must be >= 1");
    if (!select_frames(t, skip, count, err)) return fail(file + ": --skip/--frames: " + err);
  }
  for (int i = 0; i < n; i++)
    if (!(t.radius[i] >= 0.0))
      return fail(file + ": particle " + std::to_string(t.ids[i]) +
                  " has a negative or non-finite radius");

  if (cmd == "psi6" || cmd == "psi6-atom") {
    Psi6Options o;
    o.k = static_cast<int>(num("k", 6));
    o.cutoff = num("cutoff", 0.0);
    o.threshold = num("threshold", 0.7);
    if (o.k < 1) return fail("--k " + opt["k"] + " must be >= 1");
    if (o.cutoff < 0.0) return fail("--cutoff " + opt["cutoff"] + " must be > 0");
    if (o.threshold <= 0.0 || o.threshold > 1.0)
      return fail("--threshold " + opt["threshold"] + " must be in (0, 1]");
    if (o.cutoff == 0.0 && n <= o.k)
      return fail(std::to_string(n) + " particles, fewer than k + 1 = " + std::to_string(o.k + 1));
    const int dims[2] = {d0, d1};
    for (int c = 0; c < 2; c++) {
      o.lo[c] = t.lo[dims[c]];
      o.hi[c] = t.hi[dims[c]];
      o.periodic[c] = t.periodic[dims[c]];
    }
    std::vector<double> xy(2 * n);
    auto frame_psi6 = [&](int f) {
      for (int i = 0; i < n; i++) {
        xy[2 * i] = t.wrapped[((size_t) f * n + i) * 3 + d0];
        xy[2 * i + 1] = t.wrapped[((size_t) f * n + i) * 3 + d1];
      }
      return psi6(xy.data(), t.radius.data(), n, o);
    };
    if (cmd == "psi6") {
      std::printf("# frame time mean_psi6 gb_area_fraction gb_small_fraction n_gb\n");
      for (int f = 0; f < t.nframes; f++) {
        const auto r = frame_psi6(f);
        std::printf("%d %.17g %.17g %.17g %.17g %d\n", f, t.time[f], r.mean_mag, r.gb_area_fraction,
                    r.gb_small_fraction, r.ngb);
      }
    } else {
      const int f = static_cast<int>(num("frame", 0));
      if (f < 0 || f >= t.nframes)
        return fail("--frame " + std::to_string(f) + " out of range 0.." +
                    std::to_string(t.nframes - 1));
      const auto r = frame_psi6(f);
      std::printf("# id psi6 re im neighbours (frame %d, time %.17g)\n", f, t.time[f]);
      for (int i = 0; i < n; i++)
        std::printf("%lld %.17g %.17g %.17g %d\n", t.ids[i], r.mag[i], r.re[i], r.im[i],
                    r.nneigh[i]);
    }
    return 0;
  }

  // displacement analyses: positions in the analysis dimension
  const int dim = opt.count("plane") || t.dim == 2 ? 2 : 3;
  std::vector<double> p(static_cast<size_t>(t.nframes) * n * dim);
  for (int f = 0; f < t.nframes; f++)
    for (int i = 0; i < n; i++) {
      const double *x = &t.pos[((size_t) f * n + i) * 3];
      double *q = &p[((size_t) f * n + i) * dim];
      if (dim == 3)
        for (int a = 0; a < 3; a++) q[a] = x[a];
      else {
        q[0] = x[d0];
        q[1] = x[d1];
      }
    }
  if (cmd == "msd") {
    if (t.nframes < 2) return fail("msd needs at least 2 frames");
    MsdResult r;
    const std::string lags = opt.count("lags") ? opt["lags"] : "10";
    if (lags == "all")
      r = msd_fft(p.data(), t.nframes, n, dim);
    else {
      const int per = static_cast<int>(num("lags", 10, true));
      if (per < 1) return fail("--lags " + lags + " must be all or a whole number >= 1");
      r = msd_direct(p.data(), t.nframes, n, dim, log_lags(t.nframes, per));
    }
    std::printf("# lag(frames) time msd dr4 alpha2 (%dd, %d particles, %d frames)\n", dim, n,
                t.nframes);
    for (size_t q = 0; q < r.lag.size(); q++)
      std::printf("%d %.17g %.17g %.17g %.17g\n", r.lag[q], t.time[r.lag[q]] - t.time[0], r.msd[q],
                  r.m4[q], r.alpha2[q]);
    // t*: an interior maximum of alpha2 over lags peak-min .. peak-max (default 1 .. a third of
    // the run: longer lags have few independent origins), or none
    const int plo = static_cast<int>(num("peak-min", 1, true));
    const int phi = static_cast<int>(num("peak-max", std::max(2, t.nframes / 3), true));
    if (plo < 0 || phi <= plo) return fail("--peak-min and --peak-max must give 0 <= min < max");
    const int k = alpha2_peak(r, plo, phi);
    if (k >= 0)
      std::printf("# t*: alpha2 peaks at lag %d frames (time %.17g), alpha2 = %.17g\n", r.lag[k],
                  t.time[r.lag[k]] - t.time[0], r.alpha2[k]);
    else
      std::printf("# t*: none: alpha2 has no interior maximum over lags %d .. %d frames\n", plo,
                  phi);
    return 0;
  }
  if (cmd == "vanhove" || cmd == "strings") {
    const int lag = static_cast<int>(num("lag", 0));
    if (lag < 1 || lag >= t.nframes)
      return fail("--lag must be between 1 and " + std::to_string(t.nframes - 1) + " frames");
    if (cmd == "vanhove") {
      // all origins pooled
      std::vector<double> dr;
      for (int f = 0; f + lag < t.nframes; f++)
        for (int i = 0; i < n; i++)
          for (int a = 0; a < dim; a++)
            dr.push_back(p[((size_t) (f + lag) * n + i) * dim + a] -
                         p[((size_t) f * n + i) * dim + a]);
      const int bins = static_cast<int>(num("bins", 50, true));
      if (bins < 1) return fail("--bins " + opt["bins"] + " must be >= 1");
      const auto v = van_hove(dr.data(), static_cast<int>(dr.size() / dim), dim, bins);
      std::printf("# r P_measured P_gaussian (<dr^2> = %.17g, r* = %.17g)\n", v.msd, v.rstar);
      for (size_t b = 0; b < v.r.size(); b++)
        std::printf("%.17g %.17g %.17g\n", v.r[b], v.measured[b], v.gaussian[b]);
      return 0;
    }
    // strings, sliding the origin over the run
    double dmax = 0.0;
    for (int i = 0; i < n; i++) dmax = std::max(dmax, 2.0 * t.radius[i]);
    if (!t.has_radius && !opt.count("delta"))
      return fail("strings: the file has no radius or diameter column; give --delta D (0.6 "
                  "diameters in the file's length unit)");
    const double delta = num("delta", 0.6 * dmax);
    const double rstar = num("rstar", 0.0), fraction = num("fraction", 0.0);
    if (opt.count("rstar") && opt.count("fraction"))
      return fail("strings take --rstar R or --fraction F, not both");
    if (!opt.count("rstar") && !opt.count("fraction"))
      return fail("strings need --rstar R or --fraction F");
    if (opt.count("rstar") && !(rstar > 0.0))
      return fail("--rstar " + opt["rstar"] + " must be > 0 (a distance)");
    if (opt.count("fraction") && !(fraction > 0.0 && fraction <= 1.0))
      return fail("--fraction " + opt["fraction"] + " must be in (0, 1]");
    if (!(delta > 0.0))
      return fail("--delta " + (opt.count("delta") ? opt["delta"] : std::to_string(delta)) +
                  " must be > 0");
    double lo[3], hi[3];
    bool per[3];
    const int dims[3] = {dim == 3 ? 0 : d0, dim == 3 ? 1 : d1, 2};
    for (int a = 0; a < dim; a++) {
      lo[a] = t.lo[dims[a]];
      hi[a] = t.hi[dims[a]];
      per[a] = t.periodic[dims[a]];
    }
    const bool hist = num("histogram", 0.0) != 0.0;
    std::vector<long long> pooled;
    if (!hist)
      std::printf("# origin time n_mobile n_strings n_strings_ge2 mean_number mean_weight "
                  "mean_number_ge2 mean_weight_ge2 (delta %.6g)\n",
                  delta);
    for (int f = 0; f + lag < t.nframes; f++) {
      const double *x0 = &p[(size_t) f * n * dim], *x1 = &p[(size_t) (f + lag) * n * dim];
      std::vector<double> dr(static_cast<size_t>(n) * dim);
      for (size_t k = 0; k < dr.size(); k++) dr[k] = x1[k] - x0[k];
      const auto mob = mobile_particles(dr.data(), n, dim, rstar, fraction);
      const auto s = strings(x0, x1, mob.data(), n, dim, delta, lo, hi, per);
      if (hist) {
        if (pooled.size() < s.histogram.size()) pooled.resize(s.histogram.size(), 0);
        for (size_t L = 0; L < s.histogram.size(); L++) pooled[L] += s.histogram[L];
        continue;
      }
      std::printf("%d %.17g %d %d %d %.17g %.17g %.17g %.17g\n", f, t.time[f], s.nmobile,
                  s.nstrings, s.nstrings_multi, s.mean_number, s.mean_weight, s.mean_number_multi,
                  s.mean_weight_multi);
    }
    if (hist) {
      std::printf("# length strings (all origins pooled)\n");
      for (size_t L = 1; L < pooled.size(); L++) std::printf("%zu %lld\n", L, pooled[L]);
    }
    return 0;
  }
  return fail("unknown analysis " + cmd + ": use psi6, psi6-atom, msd, vanhove or strings");
}
