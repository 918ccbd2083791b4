// The movbed launcher: LIGGGHTS' main() plus style registration and an extended -h.
#include "movbed/coupler/launcher.h"

#include <dlfcn.h>
#include <mpi.h>

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "error.h"
#include "input.h"
#include "lammps.h"
#include "liggghts_private_access.h"
#include "movbed/coupler/paired_comm.h"
#include "universe.h"

namespace movbed::coupler {
namespace {

bool is_help_switch(const char* arg) {
  return std::strcmp(arg, "-h") == 0 || std::strcmp(arg, "-help") == 0;
}

int world_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

// LIGGGHTS prints -h text and exits inside its constructor, so movbed builds the instance without
// the switch (and without a log file), prints LIGGGHTS' help, then its own table.
int print_help(int argc, char** argv, const std::vector<StyleEntry>& styles) {
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i)
    if (!is_help_switch(argv[i])) args.push_back(argv[i]);
  char log_switch[] = "-log";
  char log_none[] = "none";
  args.push_back(log_switch);
  args.push_back(log_none);
  auto lmp = std::make_unique<LAMMPS_NS::LAMMPS>(static_cast<int>(args.size()), args.data(),
                                                 MPI_COMM_WORLD);
  if (lmp->universe->me == 0 && lmp->screen != nullptr) {
    detail::print_liggghts_help(*lmp);
    std::fprintf(lmp->screen, "* movbed styles (registered by the movbed launcher):\n\n%s\n",
                 format_style_table(styles).c_str());
    std::fprintf(lmp->screen,
                 "* movbed command-line switch:\n\n"
                 "-comm paired    the two ghost swaps of each dimension in flight together "
                 "(the default)\n"
                 "-comm liggghts  LIGGGHTS' own Comm, one swap after another (the same "
                 "values)\n\n");
  }
  return 0;
}

// Writes `text` on rank 0 to the screen and the log file, as LIGGGHTS' own messages go.
void print_to_screen_and_log(LAMMPS_NS::LAMMPS& lmp, const std::string& text) {
  if (lmp.universe->me != 0) return;
  if (lmp.screen != nullptr) std::fputs(text.c_str(), lmp.screen);
  if (lmp.logfile != nullptr) std::fputs(text.c_str(), lmp.logfile);
}

// "movbed: registered N styles (names)"; after a clear "movbed: after clear, registered N
// styles again (names)", and where it put the paired Comm back "; -comm paired: the paired Comm
// again".
std::string registration_banner(const std::vector<StyleEntry>& styles, bool after_clear = false,
                                bool paired = false) {
  std::string names;
  for (const StyleEntry& entry : styles)
    names += (names.empty() ? "" : ", ") + std::string(kind_name(entry.kind)) + " " + entry.name;
  return std::string("movbed: ") + (after_clear ? "after clear, " : "") + "registered " +
         std::to_string(styles.size()) + " styles" + (after_clear ? " again" : "") + " (" + names +
         ")" + (after_clear && paired ? "; -comm paired: the paired Comm again" : "") + "\n";
}

// The instance the launcher runs the script on, what it registered there and which Comm it
// installed: done again after each `clear` (after_post_create).
struct Launched {
  LAMMPS_NS::LAMMPS* lmp = nullptr;
  const std::vector<StyleEntry>* styles = nullptr;
  bool paired = true;
};
Launched launched;

// LIGGGHTS' clear (Input::clear: LAMMPS::destroy, create, post_create) builds a new Modify,
// whose style maps hold only the compiled styles, and a new LIGGGHTS Comm. On the launcher's
// instance, once post_create has run, the styles go into the new maps and (-comm paired) the
// paired Comm takes the new Comm's place, as at the start: a movbed style works after `clear`
// as before it. The constructor's own post_create, before the launcher has the instance, and
// other instances (that of -h) are left as they are.
void after_post_create(LAMMPS_NS::LAMMPS& lmp) {
  if (launched.lmp != &lmp || launched.styles == nullptr) return;
  if (launched.paired) install_paired_comm(lmp);
  try {
    register_styles(lmp, *launched.styles);  // the table was checked at the start
  } catch (const StyleConflict& conflict) {
    lmp.error->all(FLERR, conflict.what());
  }
  print_to_screen_and_log(lmp, registration_banner(*launched.styles, true, launched.paired));
}

}  // namespace

int run_liggghts_with_styles(int argc, char** argv, const std::vector<StyleEntry>& styles,
                             const std::string& note) {
  // movbed's own switch, taken out before LIGGGHTS reads the line: -comm paired (the default:
  // movbed::coupler::PairedComm) or -comm liggghts (LIGGGHTS' own Comm)
  std::vector<char*> args(argv, argv + argc);
  bool paired = true;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (std::strcmp(args[i], "-comm") != 0) continue;
    const char* value = i + 1 < args.size() ? args[i + 1] : "";
    if (std::strcmp(value, "paired") != 0 && std::strcmp(value, "liggghts") != 0) {
      if (world_rank() == 0)
        std::fprintf(stderr,
                     "ERROR: movbed: command-line switch -comm must be 'paired' or 'liggghts' "
                     "(found '%s')\n",
                     value);
      return 1;
    }
    paired = std::strcmp(value, "paired") == 0;
    args.erase(args.begin() + static_cast<std::ptrdiff_t>(i),
               args.begin() + static_cast<std::ptrdiff_t>(i) + 2);
    --i;
  }
  const int count = static_cast<int>(args.size());
  for (int i = 1; i < count; ++i)
    if (is_help_switch(args[i])) return print_help(count, args.data(), styles);

  auto lmp = std::make_unique<LAMMPS_NS::LAMMPS>(count, args.data(), MPI_COMM_WORLD);
  launched = {lmp.get(), &styles, paired};
  if (paired) install_paired_comm(*lmp);
  try {
    register_styles(*lmp, styles);
  } catch (const StyleConflict& conflict) {
    if (world_rank() == 0) std::fprintf(stderr, "ERROR: %s\n", conflict.what());
    print_to_screen_and_log(*lmp, std::string("ERROR: ") + conflict.what() + "\n");
    return 1;
  }
  print_to_screen_and_log(*lmp, registration_banner(styles));
  if (!note.empty() && lmp->universe->nprocs > 1) print_to_screen_and_log(*lmp, note);
  lmp->input->file();
  launched = {};
  return 0;
}

// NOTE: hand runs 2026-12-25 on the 2-core bench machine (a virtual machine whose kernel uses
// PTI), Open MPI 4.1, 2 ranks, CMA (the default) against none, runs alternating: MPI_Sendrecv of
// 4 KB took 5.3-6.5 us against 2.9-3.6 us, 32 KB 6.3-6.6 against 4.6-4.7 us, 64 KB 7.5-7.7
// against 6.8-7.0 us, 512 KB 33-35 against 51-53 us and 4 MB 272-282 against 407-415 us (the
// kernel's single copy wins for large messages). A step of the DEM sends messages of 3-10 KB
// (sphere motion and sphere forces: fix multisphere/pgs, bench scenes at 2 ranks, mean and
// largest) and the ghosts' update up to about 40 KB: bench rain (bench/dem_vs_stock, 2000
// steps, history liggghts) took 3.35-3.45 s against 3.25-3.39 s, LIGGGHTS' Comm time
// 0.141-0.149 s against 0.108-0.116 s; the channel demo (cases/channel, 2 ranks, 1 s of flow)
// 16.55-16.92 s against 15.75-15.91 s.
bool copy_through_shared_memory(const std::string& meltdown, bool user_chose) {
  return !user_chose && meltdown.find("PTI") != std::string::npos;
}

namespace {

constexpr const char* kNodeCopy = "btl_vader_single_copy_mechanism";

// Whether the environment or one of Open MPI's parameter files (those named by
// OMPI_MCA_mca_base_param_files, else the user's and the system's) sets the node copy.
bool node_copy_chosen() {
  if (std::getenv((std::string("OMPI_MCA_") + kNodeCopy).c_str()) != nullptr ||
      std::getenv("OMPI_MCA_btl_sm_single_copy_mechanism") != nullptr)
    return true;
  std::vector<std::string> files;
  if (const char* listed = std::getenv("OMPI_MCA_mca_base_param_files")) {
    std::stringstream list(listed);
    for (std::string f; std::getline(list, f, ':');) files.push_back(f);
  } else {
    if (const char* home = std::getenv("HOME"))
      files.push_back(std::string(home) + "/.openmpi/mca-params.conf");
    if (const char* prefix = std::getenv("OPAL_PREFIX"))
      files.push_back(std::string(prefix) + "/etc/openmpi-mca-params.conf");
    files.push_back("/etc/openmpi/openmpi-mca-params.conf");
  }
  for (const std::string& f : files) {
    std::ifstream in(f);
    for (std::string line; std::getline(in, line);)
      if (line.substr(0, line.find('#')).find("single_copy_mechanism") != std::string::npos)
        return true;
  }
  return false;
}

}  // namespace

std::string choose_node_copy() {
#ifdef OPEN_MPI
  std::ifstream in("/sys/devices/system/cpu/vulnerabilities/meltdown");
  std::string meltdown;
  std::getline(in, meltdown);
  if (!copy_through_shared_memory(meltdown, node_copy_chosen())) return "";
  setenv((std::string("OMPI_MCA_") + kNodeCopy).c_str(), "none", 0);
  return std::string(
             "movbed: Open MPI copies the messages between ranks on a node through "
             "shared memory (") +
         kNodeCopy +
         " none): this kernel isolates page tables (PTI), which makes Open MPI's default copy "
         "by the kernel (a system call per message) the slower one for the messages of a step; "
         "OMPI_MCA_" +
         kNodeCopy + "=cma keeps the default\n";
#else
  return "";
#endif
}

}  // namespace movbed::coupler

// LAMMPS::post_create, wrapped: LIGGGHTS' own (the next definition in the lookup order, that of
// libliggghts), then after_post_create. The library calls its exported member functions
// through its procedure linkage table, so this definition in the executable (exported: the
// library defines the same symbol) takes the calls of its constructor and of Input::clear.
// NOTE: LIGGGHTS 3.8.0 (Debian 12) has no hook at `clear`; Input::execute_command handles
// the command itself. Test launcher.clear: a movbed style after `clear`, at 1 and 2 ranks.
void LAMMPS_NS::LAMMPS::post_create() {
  using Original = void (*)(LAMMPS_NS::LAMMPS*);
  static const Original original = [] {
    Original found = nullptr;
    void* symbol = dlsym(RTLD_NEXT, "_ZN9LAMMPS_NS6LAMMPS11post_createEv");
    static_assert(sizeof(found) == sizeof(symbol));
    if (symbol != nullptr) std::memcpy(&found, &symbol, sizeof(found));
    return found;
  }();
  if (original == nullptr) {
    std::fprintf(stderr, "ERROR: movbed: LIGGGHTS' LAMMPS::post_create was not found (%s)\n",
                 dlerror());
    std::abort();
  }
  original(this);
  movbed::coupler::after_post_create(*this);
}
