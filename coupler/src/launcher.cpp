// The movbed launcher: LIGGGHTS' main() plus style registration and an extended -h.
#include "movbed/coupler/launcher.h"

#include <dlfcn.h>
#include <mpi.h>

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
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

int run_liggghts_with_styles(int argc, char** argv, const std::vector<StyleEntry>& styles) {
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
  lmp->input->file();
  launched = {};
  return 0;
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
