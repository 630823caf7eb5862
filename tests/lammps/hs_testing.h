// A small fixture for running LAMMPS input through the C++ API with the plugin loaded.

#ifndef HS_TESTING_H
#define HS_TESTING_H

#include "error.h"
#include "exceptions.h"
#include "info.h"
#include "input.h"
#include "lammps.h"
#include "utils.h"
#include "variable.h"

#include <gtest/gtest.h>

#include <mpi.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

extern bool verbose;

class LAMMPSFixture : public ::testing::Test {
 protected:
  LAMMPS_NS::LAMMPS *lmp = nullptr;

  void SetUp() override { create(); }
  void TearDown() override { destroy(); }

  void create()
  {
    std::vector<const char *> args = {"test", "-log", "none", "-echo", "none", "-nocite"};
    if (!verbose) {
      args.push_back("-screen");
      args.push_back("none");
    }
    lmp = new LAMMPS_NS::LAMMPS(args.size(), (char **) args.data(), MPI_COMM_WORLD);
    command("plugin load " HARDSPHERE_PLUGIN);
  }
  void destroy()
  {
    delete lmp;
    lmp = nullptr;
  }

  void command(const std::string &line) { lmp->input->one(line); }
  void commands(const std::vector<std::string> &lines)
  {
    for (const auto &l : lines) command(l);
  }
  double value(const std::string &expr)
  {
    command("variable hs_tmp equal " + expr);
    return lmp->input->variable->compute_equal("v_hs_tmp");
  }
  // A serial instance on this rank alone with the plugin, for the same scene as a reference.
  // Plugins are registered per process, so the fixture's own instance is destroyed first
  // (call create() after deleting the reference).
  LAMMPS_NS::LAMMPS *serial_reference()
  {
    destroy();
    std::vector<const char *> args = {"ref",  "-log",    "none",    "-echo",
                                      "none", "-nocite", "-screen", "none"};
    auto *ref = new LAMMPS_NS::LAMMPS(args.size(), (char **) args.data(), MPI_COMM_SELF);
    ref->input->one("plugin load " HARDSPHERE_PLUGIN);
    return ref;
  }
  int nprocs() const
  {
    int n;
    MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
  }
};

// The data lines (not empty, not starting with #) of a file that rank 0 wrote, read on rank 0
// after all ranks got here; empty on the other ranks. The file is removed.
inline std::vector<std::string> rank0_data_lines(const std::string &file)
{
  MPI_Barrier(MPI_COMM_WORLD);
  int me;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  std::vector<std::string> lines;
  if (me != 0) return lines;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  std::remove(file.c_str());
  return lines;
}

// The whole text of a file (a LAMMPS log) that rank 0 wrote, read on rank 0 after all ranks
// got here; empty on the other ranks. The file is removed.
inline std::string rank0_text(const std::string &file)
{
  MPI_Barrier(MPI_COMM_WORLD);
  int me;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  if (me != 0) return std::string();
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(file.c_str());
  return text;
}

// Expect a LAMMPS error whose message matches the regex.
#define EXPECT_LMP_ERROR(pattern, cmd)                                           \
  do {                                                                           \
    bool thrown = false;                                                         \
    try {                                                                        \
      cmd;                                                                       \
    } catch (LAMMPS_NS::LAMMPSAbortException & e) {                              \
      thrown = true;                                                             \
      ADD_FAILURE() << "abort instead of error: " << e.what();                   \
    } catch (LAMMPS_NS::LAMMPSException & e) {                                   \
      thrown = true;                                                             \
      EXPECT_TRUE(std::regex_search(std::string(e.what()), std::regex(pattern))) \
          << "message: " << e.what();                                            \
    }                                                                            \
    EXPECT_TRUE(thrown) << "no error from: " #cmd;                               \
  } while (0)

#endif
