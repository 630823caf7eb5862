/* ----------------------------------------------------------------------
   HARDSPHERE - hard-sphere granular dynamics for LAMMPS
   Copyright (C) 2026 The HARDSPHERE developers. GPL-2.0, see LICENSE.
------------------------------------------------------------------------- */

// Plugin entry point: registers the HARDSPHERE styles with LAMMPS ("plugin load").

#include "lammpsplugin.h"
#include "version.h"

#include "compute_psi6_atom.h"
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

static Fix *fix_nve_hardsphere_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixNVEHardsphere(lmp, argc, argv);
}

static Fix *fix_msd_origins_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixMSDOrigins(lmp, argc, argv);
}

static Fix *fix_strings_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixStrings(lmp, argc, argv);
}

static Compute *compute_psi6_atom_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new ComputePsi6Atom(lmp, argc, argv);
}

static Fix *fix_wall_hardsphere_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixWallHardsphere(lmp, argc, argv);
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  lammpsplugin_t plugin;
  auto register_plugin = (lammpsplugin_regfunc) regfunc;

  plugin.version = LAMMPS_VERSION;
  plugin.author = "The HARDSPHERE developers";
  plugin.handle = handle;

  plugin.style = "pair";
  plugin.name = "hardsphere";
  plugin.info = "hard-sphere collision coefficients (HARDSPHERE)";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &pair_hardsphere_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "nve/hardsphere";
  plugin.info = "hard-sphere event-driven integrator (HARDSPHERE)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_nve_hardsphere_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "wall/hardsphere";
  plugin.info = "hard walls for fix nve/hardsphere: planes, boxes, cylinders (HARDSPHERE)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_wall_hardsphere_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "msd/origins";
  plugin.info = "MSD over all time origins, non-Gaussian parameter (HARDSPHERE)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_msd_origins_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "strings";
  plugin.info = "Donati strings of mobile particles over a lag (HARDSPHERE)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_strings_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "compute";
  plugin.name = "psi6/atom";
  plugin.info = "bond-orientational order psi6 and grain boundaries (HARDSPHERE)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &compute_psi6_atom_creator;
  (*register_plugin)(&plugin, lmp);
}
