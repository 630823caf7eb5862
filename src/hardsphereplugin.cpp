/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// Plugin entry point: registers the HARDSPHERE styles with LAMMPS ("plugin load").

#include "lammpsplugin.h"
#include "version.h"

#include "compute_psi6_atom.h"
#include "fix_gravity_tree.h"
#include "fix_msd_origins.h"
#include "fix_nve_hardsphere.h"
#include "fix_strings.h"
#include "fix_wall_hardsphere.h"
#include "pair_hardsphere.h"

using namespace LAMMPS_NS;

static Pair *pair_hardsphere_creator(LAMMPS *lmp)
{
  return new PairHardsphere(lmp);
}

// fixes and computes share one constructor signature
template <class Style, class Base> static Base *creator(LAMMPS *lmp, int argc, char **argv)
{
  return new Style(lmp, argc, argv);
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto register_plugin = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.author = "The HARDSPHERE developers";
  plugin.handle = handle;

  plugin.style = "pair";
  plugin.name = "hardsphere";
  plugin.info = "hard-sphere collision coefficients (HARDSPHERE)";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &pair_hardsphere_creator;
  (*register_plugin)(&plugin, lmp);

  struct Entry {
    const char *style, *name, *info;
    lammpsplugin_factory2 *create;
  };
  const Entry entries[] = {
      {"fix", "nve/hardsphere", "hard-sphere event-driven integrator (HARDSPHERE)",
       (lammpsplugin_factory2 *) &creator<FixNVEHardsphere, Fix>},
      {"fix", "wall/hardsphere",
       "hard walls for fix nve/hardsphere: planes, boxes, cylinders, disks, tubes (HARDSPHERE)",
       (lammpsplugin_factory2 *) &creator<FixWallHardsphere, Fix>},
      {"fix", "msd/origins", "MSD over all time origins, non-Gaussian parameter (HARDSPHERE)",
       (lammpsplugin_factory2 *) &creator<FixMSDOrigins, Fix>},
      {"fix", "strings", "Donati strings of mobile particles over a lag (HARDSPHERE)",
       (lammpsplugin_factory2 *) &creator<FixStrings, Fix>},
      {"fix", "gravity/tree",
       "self-gravity between particles: direct sum or Barnes-Hut octree (HARDSPHERE)",
       (lammpsplugin_factory2 *) &creator<FixGravityTree, Fix>},
      {"compute", "psi6/atom", "bond-orientational order psi6 and grain boundaries (HARDSPHERE)",
       (lammpsplugin_factory2 *) &creator<ComputePsi6Atom, Compute>},
  };
  for (const Entry &e : entries) {
    plugin.style = e.style;
    plugin.name = e.name;
    plugin.info = e.info;
    plugin.creator.v2 = e.create;
    (*register_plugin)(&plugin, lmp);
  }
}
