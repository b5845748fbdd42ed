// `clogmap render SNAPSHOT --out FILE.png|svg` (one hopper state) and `clogmap render DIR --out
// movie.gif|mp4` (every dump of a --snapshot-dir in time order), drawn by plot/clogmap_render.py.
#include <filesystem>
#include <fstream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/output_files.hpp"
#include "cli/plot_script.hpp"
#include "config/run_config_json.hpp"

namespace clogmap::cli {
namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::string snapshot, out, color = "speed";
};

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A LAMMPS text dump starts with ITEM: TIMESTEP (or ITEM: TIME with dump_modify time yes).
void check_dump(const std::string& path) {
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  if (!in || (first != "ITEM: TIMESTEP" && first != "ITEM: TIME"))
    throw config::InputError(path, "not a LAMMPS text dump (its first line is not ITEM: TIMESTEP or ITEM: TIME)");
}

int render_command(const RenderArgs& args) {
  if (args.color != "speed" && args.color != "contacts" && args.color != "size" && args.color != "bond")
    throw config::InputError("--color", "unknown key \"" + args.color + "\" (expected speed|contacts|size|bond)");
  if (!fs::exists(args.snapshot)) throw config::InputError(args.snapshot, "no such file or folder");
  if (fs::is_directory(args.snapshot)) {
    if (!ends_with(args.out, ".gif") && !ends_with(args.out, ".mp4"))
      throw config::InputError("--out", "a movie of a snapshot folder is a .gif or .mp4, got \"" + args.out + "\"");
    std::size_t dumps = 0;
    for (const auto& entry : fs::directory_iterator(args.snapshot))
      if (entry.path().extension() == ".lammpstrj") {
        check_dump(entry.path().string());
        ++dumps;
      }
    if (dumps == 0)
      throw config::InputError(args.snapshot, "no *.lammpstrj dumps (write them with clogmap run --snapshot-dir)");
  } else {
    if (!ends_with(args.out, ".png") && !ends_with(args.out, ".svg"))
      throw config::InputError("--out", "a snapshot renders to .png or .svg, got \"" + args.out + "\"");
    check_dump(args.snapshot);
  }
  const fs::path parent = fs::path(args.out).parent_path();
  if (!parent.empty() && !fs::is_directory(parent))
    throw config::InputError("--out", parent.string() + " is not a folder");
  const auto script = find_plot_script("clogmap_render.py");
  if (!script) throw std::runtime_error("plot/clogmap_render.py not found next to the binary or in the source tree");
  const int status = run_plot_script(*script, {args.snapshot, "--out", args.out, "--color", args.color});
  if (status == 127) throw std::runtime_error("cannot start " + python_interpreter());
  return status == 0 ? 0 : status == 2 ? 2 : 1;
}

}  // namespace

void add_render_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Picture of a hopper state from a snapshot dump (png|svg), or a movie of a snapshot folder (gif|mp4)");
  cmd->add_option("snapshot", args->snapshot, "A .lammpstrj dump of clogmap run --snapshot-dir, or that folder")
      ->required();
  cmd->add_option("--out", args->out, "FILE.png|svg for a dump, movie.gif|mp4 for a folder")->required();
  cmd->add_option("--color", args->color, "Disk colour: speed (default), contacts, size or bond");
  cmd->callback([args, &exit_status] { exit_status = guarded("render", [&] { return render_command(*args); }); });
}

}  // namespace clogmap::cli
