/* ----------------------------------------------------------------------
   HARDSPHERE: hard-sphere granular dynamics for LAMMPS (plugin).
   GPL-2.0, as LAMMPS.
------------------------------------------------------------------------- */

#include "hs_gravity.h"

#include <algorithm>
#include <cmath>

namespace HardSphere {

void gravity_pair(const double *d, double m, double h, double *a, double &phi)
{
  const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const double r = std::sqrt(r2);
  double fac, wp;
  if (h <= 0.0 || r >= h) {
    fac = 1.0 / (r2 * r);
    wp = -1.0 / r;
  } else {
    // cubic spline of support h (Monaghan & Lattanzio 1985; GADGET-2's coefficients)
    const double u = r / h, hinv = 1.0 / h, h3inv = hinv * hinv * hinv;
    if (u < 0.5) {
      fac = h3inv * (32.0 / 3.0 + u * u * (32.0 * u - 192.0 / 5.0));
      wp = hinv * (-14.0 / 5.0 + u * u * (16.0 / 3.0 + u * u * (32.0 / 5.0 * u - 48.0 / 5.0)));
    } else {
      fac = h3inv *
          (64.0 / 3.0 - 48.0 * u + 192.0 / 5.0 * u * u - 32.0 / 3.0 * u * u * u -
           1.0 / (15.0 * u * u * u));
      wp = hinv *
          (-16.0 / 5.0 + 1.0 / (15.0 * u) +
           u * u * (32.0 / 3.0 + u * (-16.0 + u * (48.0 / 5.0 - 32.0 / 15.0 * u))));
    }
  }
  a[0] -= m * fac * d[0];
  a[1] -= m * fac * d[1];
  a[2] -= m * fac * d[2];
  phi += m * wp;
}

void gravity_direct(int nt, const double *xt, const double *rt, const long *idt, int ns,
                    const double *xs, const double *ms, const double *rs, const long *ids,
                    double *a, double *phi)
{
  const bool skip = idt && ids;
  for (int i = 0; i < nt; i++) {
    double ai[3] = {0.0, 0.0, 0.0}, pi = 0.0;
    for (int j = 0; j < ns; j++) {
      if (skip && idt[i] == ids[j]) continue;
      const double d[3] = {xt[3 * i] - xs[3 * j], xt[3 * i + 1] - xs[3 * j + 1],
                           xt[3 * i + 2] - xs[3 * j + 2]};
      gravity_pair(d, ms[j], rt[i] + rs[j], ai, pi);
    }
    a[3 * i] = ai[0];
    a[3 * i + 1] = ai[1];
    a[3 * i + 2] = ai[2];
    phi[i] = pi;
  }
}

GravityTree::GravityTree(int order, int leaf_size) :
    order_(order), leaf_size_(std::max(1, leaf_size))
{
}

void GravityTree::build(int ns, const double *xs, const double *ms, const double *rs,
                        const long *ids)
{
  x_.assign(xs, xs + 3 * ns);
  m_.assign(ms, ms + ns);
  r_.assign(rs, rs + ns);
  have_ids_ = ids != nullptr;
  id_.assign(have_ids_ ? ids : nullptr, have_ids_ ? ids + ns : nullptr);
  order_idx_.resize(ns);
  for (int i = 0; i < ns; i++) order_idx_[i] = i;
  nodes_.clear();
  if (ns == 0) return;
  double lo[3], hi[3];
  for (int k = 0; k < 3; k++) lo[k] = hi[k] = xs[k];
  for (int i = 1; i < ns; i++)
    for (int k = 0; k < 3; k++) {
      lo[k] = std::min(lo[k], xs[3 * i + k]);
      hi[k] = std::max(hi[k], xs[3 * i + k]);
    }
  double side = 0.0;
  for (int k = 0; k < 3; k++) side = std::max(side, hi[k] - lo[k]);
  side = side > 0.0 ? side * (1.0 + 1e-12) : 1.0;
  nodes_.reserve(2 * ns / leaf_size_ + 16);
  build_node(0, ns, lo, side, 0);
}

int GravityTree::build_node(int first, int count, const double *lo, double side, int depth)
{
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  {
    Node &nd = nodes_[index];
    nd.first = first;
    nd.count = count;
    std::fill(nd.child, nd.child + 8, -1);
    nd.leaf = count <= leaf_size_ || depth >= 48;
    finish_node(nd);
    nd.side = side;
    for (int k = 0; k < 3; k++) nd.centre[k] = lo[k] + 0.5 * side;
    double s2 = 0.0;
    for (int k = 0; k < 3; k++) {
      const double c = lo[k] + 0.5 * side - nd.com[k];
      s2 += c * c;
    }
    nd.delta = std::sqrt(s2);
  }
  if (nodes_[index].leaf) return index;
  // counting sort of the sources into octants
  const double half = 0.5 * side;
  int cnt[8] = {0};
  std::vector<int> oct(count);
  for (int n = 0; n < count; n++) {
    const double *p = &x_[3 * order_idx_[first + n]];
    int o = 0;
    for (int k = 0; k < 3; k++)
      if (p[k] >= lo[k] + half) o |= 1 << k;
    oct[n] = o;
    cnt[o]++;
  }
  int start[8], pos[8];
  start[0] = 0;
  for (int o = 1; o < 8; o++) start[o] = start[o - 1] + cnt[o - 1];
  std::copy(start, start + 8, pos);
  std::vector<int> tmp(count);
  for (int n = 0; n < count; n++) tmp[pos[oct[n]]++] = order_idx_[first + n];
  std::copy(tmp.begin(), tmp.end(), order_idx_.begin() + first);
  for (int o = 0; o < 8; o++) {
    if (cnt[o] == 0) continue;
    double clo[3];
    for (int k = 0; k < 3; k++) clo[k] = lo[k] + ((o >> k) & 1 ? half : 0.0);
    const int c = build_node(first + start[o], cnt[o], clo, half, depth + 1);
    nodes_[index].child[o] = c;
  }
  return index;
}

void GravityTree::finish_node(Node &nd) const
{
  double M = 0.0, c[3] = {0.0, 0.0, 0.0}, rmax = 0.0;
  for (int n = nd.first; n < nd.first + nd.count; n++) {
    const int j = order_idx_[n];
    M += m_[j];
    for (int k = 0; k < 3; k++) c[k] += m_[j] * x_[3 * j + k];
    rmax = std::max(rmax, r_[j]);
  }
  for (int k = 0; k < 3; k++) nd.com[k] = M > 0.0 ? c[k] / M : x_[3 * order_idx_[nd.first] + k];
  nd.mass = M;
  nd.rmax = rmax;
  std::fill(nd.quad, nd.quad + 6, 0.0);
  if (order_ < 2) return;
  for (int n = nd.first; n < nd.first + nd.count; n++) {
    const int j = order_idx_[n];
    const double y[3] = {x_[3 * j] - nd.com[0], x_[3 * j + 1] - nd.com[1],
                         x_[3 * j + 2] - nd.com[2]};
    const double y2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2], m = m_[j];
    nd.quad[0] += m * (3.0 * y[0] * y[0] - y2);
    nd.quad[1] += m * (3.0 * y[1] * y[1] - y2);
    nd.quad[2] += m * (3.0 * y[2] * y[2] - y2);
    nd.quad[3] += m * 3.0 * y[0] * y[1];
    nd.quad[4] += m * 3.0 * y[0] * y[2];
    nd.quad[5] += m * 3.0 * y[1] * y[2];
  }
}

namespace {

// the field of a whole cell at offset d = x - com: monopole and, with order 2, quadrupole
inline void cell_field(const GravityTree::Node &nd, const double *d, double r2, int order,
                       double *a, double &phi)
{
  const double r = std::sqrt(r2), rinv = 1.0 / r, r3inv = rinv * rinv * rinv;
  a[0] -= nd.mass * r3inv * d[0];
  a[1] -= nd.mass * r3inv * d[1];
  a[2] -= nd.mass * r3inv * d[2];
  phi -= nd.mass * rinv;
  if (order >= 2) {
    const double *Q = nd.quad;
    const double Qd[3] = {Q[0] * d[0] + Q[3] * d[1] + Q[4] * d[2],
                          Q[3] * d[0] + Q[1] * d[1] + Q[5] * d[2],
                          Q[4] * d[0] + Q[5] * d[1] + Q[2] * d[2]};
    const double dQd = d[0] * Qd[0] + d[1] * Qd[1] + d[2] * Qd[2];
    const double r5inv = r3inv * rinv * rinv, r7inv = r5inv * rinv * rinv;
    for (int k = 0; k < 3; k++) a[k] += Qd[k] * r5inv - 2.5 * dQd * d[k] * r7inv;
    phi -= 0.5 * dQd * r5inv;
  }
}

}    // namespace

// The leaf whose cube holds x (the octant rule of the build), or -1 when there is none or when
// a sphere of radius r there would be larger than the leaf's own sources.
int GravityTree::leaf_of(const double *x, double r) const
{
  const Node &root = nodes_[0];
  for (int k = 0; k < 3; k++)
    if (!(x[k] >= root.centre[k] - 0.5 * root.side && x[k] < root.centre[k] + 0.5 * root.side))
      return -1;
  int n = 0;
  while (!nodes_[n].leaf) {
    const Node &nd = nodes_[n];
    int o = 0;
    for (int k = 0; k < 3; k++)
      if (x[k] >= nd.centre[k]) o |= 1 << k;
    n = nd.child[o];
    if (n < 0) return -1;
  }
  return r <= nodes_[n].rmax ? n : -1;
}

void GravityTree::walk_one(const double *x, double r, long id, bool skip, double theta, double *a,
                           double &phi, long &count) const
{
  std::vector<int> stack;
  stack.reserve(256);
  stack.push_back(0);
  while (!stack.empty()) {
    const Node &nd = nodes_[stack.back()];
    stack.pop_back();
    const double d[3] = {x[0] - nd.com[0], x[1] - nd.com[1], x[2] - nd.com[2]};
    const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const double reach = nd.side / theta + nd.delta + nd.rmax + r;
    if (r2 > reach * reach) {
      cell_field(nd, d, r2, order_, a, phi);
      count++;
    } else if (nd.leaf) {
      for (int n = nd.first; n < nd.first + nd.count; n++) {
        const int j = order_idx_[n];
        if (skip && id == id_[j]) continue;
        const double dj[3] = {x[0] - x_[3 * j], x[1] - x_[3 * j + 1], x[2] - x_[3 * j + 2]};
        gravity_pair(dj, m_[j], r + r_[j], a, phi);
        count++;
      }
    } else {
      for (int c = 0; c < 8; c++)
        if (nd.child[c] >= 0) stack.push_back(nd.child[c]);
    }
  }
}

void GravityTree::field(int nt, const double *xt, const double *rt, const long *idt,
                        double theta, double *a, double *phi, long *interactions) const
{
  const bool skip = idt && have_ids_;
  long count = 0;
  for (int i = 0; i < nt; i++) {
    a[3 * i] = a[3 * i + 1] = a[3 * i + 2] = 0.0;
    phi[i] = 0.0;
  }
  if (nodes_.empty() || nt == 0) {
    if (interactions) *interactions = 0;
    return;
  }
  // targets grouped by the leaf whose cube holds them (counting sort by node index)
  const int nn = static_cast<int>(nodes_.size());
  std::vector<int> leaf(nt), start(nn + 2, 0), members(nt);
  for (int i = 0; i < nt; i++) {
    leaf[i] = leaf_of(xt + 3 * i, rt[i]);
    start[leaf[i] + 2]++;    // slot 1 collects the targets walked alone
  }
  for (int n = 0; n <= nn; n++) start[n + 1] += start[n];
  {
    std::vector<int> pos(start.begin(), start.end() - 1);
    for (int i = 0; i < nt; i++) members[pos[leaf[i] + 1]++] = i;
  }
  for (int k = start[0]; k < start[1]; k++) {
    const int i = members[k];
    walk_one(xt + 3 * i, rt[i], skip ? idt[i] : 0, skip, theta, a + 3 * i, phi[i], count);
  }
  std::vector<int> stack, cells, leaves;
  stack.reserve(256);
  for (int L = 0; L < nn; L++) {
    const int k0 = start[L + 1], k1 = start[L + 2];
    if (k0 == k1) continue;
    // the interaction list of every point of leaf L's cube (targets no larger than its sources)
    const Node &lf = nodes_[L];
    const double rg = 0.5 * std::sqrt(3.0) * lf.side;
    cells.clear();
    leaves.clear();
    stack.push_back(0);
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      const Node &nd = nodes_[n];
      const double d[3] = {lf.centre[0] - nd.com[0], lf.centre[1] - nd.com[1],
                           lf.centre[2] - nd.com[2]};
      const double reach = nd.side / theta + nd.delta + nd.rmax + lf.rmax + rg;
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > reach * reach)
        cells.push_back(n);
      else if (nd.leaf)
        leaves.push_back(n);
      else
        for (int c = 0; c < 8; c++)
          if (nd.child[c] >= 0) stack.push_back(nd.child[c]);
    }
    for (int k = k0; k < k1; k++) {
      const int i = members[k];
      const double *x = xt + 3 * i;
      double ai[3] = {0.0, 0.0, 0.0}, pi = 0.0;
      for (const int n : cells) {
        const Node &nd = nodes_[n];
        const double d[3] = {x[0] - nd.com[0], x[1] - nd.com[1], x[2] - nd.com[2]};
        cell_field(nd, d, d[0] * d[0] + d[1] * d[1] + d[2] * d[2], order_, ai, pi);
      }
      count += static_cast<long>(cells.size());
      for (const int n : leaves) {
        const Node &nd = nodes_[n];
        for (int q = nd.first; q < nd.first + nd.count; q++) {
          const int j = order_idx_[q];
          if (skip && idt[i] == id_[j]) continue;
          const double dj[3] = {x[0] - x_[3 * j], x[1] - x_[3 * j + 1], x[2] - x_[3 * j + 2]};
          gravity_pair(dj, m_[j], rt[i] + r_[j], ai, pi);
          count++;
        }
      }
      a[3 * i] = ai[0];
      a[3 * i + 1] = ai[1];
      a[3 * i + 2] = ai[2];
      phi[i] = pi;
    }
  }
  if (interactions) *interactions = count;
}

}    // namespace HardSphere
