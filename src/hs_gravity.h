/* -*- c++ -*- ----------------------------------------------------------
   HARDSPHERE: hard-sphere granular dynamics for LAMMPS (plugin).
   GPL-2.0, as LAMMPS.
------------------------------------------------------------------------- */

// Self-gravity kernels, free of LAMMPS: exact direct summation and a Barnes-Hut octree with
// monopoles or quadrupoles. Spheres attract as point masses at r >= R_i + R_j; overlapping
// spheres (r < R_i + R_j) through the compact cubic-spline kernel of Monaghan and Lattanzio
// (1985), as GADGET-2 writes it, with h = R_i + R_j, so that the force is exactly Newtonian from
// contact outward (pkdgrav's choice of softening only where spheres overlap). Accelerations are
// G times the returned field; potentials are per unit mass of the target.

#ifndef HS_GRAVITY_H
#define HS_GRAVITY_H

#include <vector>

namespace HardSphere {

// The field of a point mass m at distance vector d = x_target - x_source (|d| = r), softened
// with the spline kernel of support h when r < h (h <= 0: no softening). Adds -m d / r^3
// (softened) to a and -m / r (softened) to phi, both without the factor G.
void gravity_pair(const double *d, double m, double h, double *a, double &phi);

// Exact direct summation. Targets t = 0..nt-1 at xt with radii rt; sources s = 0..ns-1 at xs
// with masses ms and radii rs. A target and a source with the same id (ids may be null: then
// no pair is skipped) are the same particle and are skipped. a (3 nt) and phi (nt) are
// overwritten with the field without G.
void gravity_direct(int nt, const double *xt, const double *rt, const long *idt, int ns,
                    const double *xs, const double *ms, const double *rs, const long *ids,
                    double *a, double *phi);

// Barnes-Hut octree over a set of sources.
class GravityTree {
 public:
  struct Node {
    double com[3];           // centre of mass
    double mass;
    double quad[6];          // traceless quadrupole about com: xx yy zz xy xz yz
    double side;             // edge of the (cubic) cell
    double centre[3];        // its geometric centre
    double delta;            // distance from com to the cell's geometric centre
    double rmax;             // largest source radius in the cell (softening reach)
    int first, count;        // sources order[first .. first + count)
    int child[8];            // -1: none
    bool leaf;
  };

  // order: 0 monopoles only, 2 quadrupoles. leaf_size: sources per leaf at most.
  explicit GravityTree(int order = 2, int leaf_size = 8);

  void build(int ns, const double *xs, const double *ms, const double *rs, const long *ids);
  // The field at the targets (as gravity_direct). theta: opening angle, 0 < theta < 1; a
  // cell is used whole when the distance from its centre of mass to the target exceeds
  // side / theta + delta + rmax + r_target: the geometric criterion with the safety term of
  // Barnes (1994) (delta, the offset of the centre of mass from the cell centre, opens cells
  // whose mass sits near the target, where the plain criterion can give unbounded errors), and
  // the radii, which keep overlapping pairs exact.
  // The walk is done once per leaf of the tree for all targets inside that leaf's cube (an
  // interaction list shared by them), with the criterion met by every point of the cube: each
  // target's field is then at least as accurate as with a walk of its own, and it depends only
  // on the sources and the target, not on which other targets are asked for (so the result is
  // the same however the targets are split among calls or ranks). Targets outside every leaf,
  // or larger than the leaf's sources, get a walk of their own.
  void field(int nt, const double *xt, const double *rt, const long *idt, double theta, double *a,
             double *phi, long *interactions = nullptr) const;

  const std::vector<Node> &nodes() const { return nodes_; }

 private:
  int order_, leaf_size_;
  std::vector<Node> nodes_;
  std::vector<int> order_idx_;
  std::vector<double> x_, m_, r_;
  std::vector<long> id_;
  bool have_ids_ = false;
  int build_node(int first, int count, const double *lo, double side, int depth);
  int leaf_of(const double *x, double r) const;
  void walk_one(const double *x, double r, long id, bool skip, double theta, double *a,
                double &phi, long &count) const;
  void finish_node(Node &nd) const;
};

}    // namespace HardSphere

#endif
