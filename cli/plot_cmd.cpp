// `clogmap plot DIR`: every figure of a finished sweep into DIR/plots/ (plot/clogmap_plot.py).
#include <filesystem>
#include <memory>

#include "cli/commands.hpp"
#include "cli/output_files.hpp"
#include "cli/plot_script.hpp"
#include "config/run_config_json.hpp"
#include "sweep/folder.hpp"

namespace clogmap::cli {
namespace {

namespace fs = std::filesystem;

struct PlotArgs {
  std::string dir, out, format = "png";
};

int plot_command(const PlotArgs& args) {
  if (args.format != "svg" && args.format != "png" && args.format != "pdf")
    throw config::InputError("--format", "\"" + args.format + "\" is not one of svg, png, pdf");
  if (!fs::is_directory(args.dir)) throw config::InputError(args.dir, "not a folder");
  if (!fs::is_regular_file(fs::path(args.dir) / sweep::kSpecFile))
    throw config::InputError(args.dir, std::string("not a sweep folder (no ") + sweep::kSpecFile + ")");
  if (!fs::is_regular_file(fs::path(args.dir) / "results.h5"))
    throw config::InputError(args.dir, "no results.h5 yet (sweep unfinished? see `clogmap status " + args.dir + "`)");
  if (!args.out.empty() && fs::exists(args.out) && !fs::is_directory(args.out))
    throw config::InputError("--out", args.out + " exists and is not a folder");
  const auto script = find_plot_script("clogmap_plot.py");
  if (!script) throw std::runtime_error("plot/clogmap_plot.py not found next to the binary or in the source tree");
  std::vector<std::string> script_args{args.dir, "--format", args.format};
  if (!args.out.empty()) script_args.insert(script_args.end(), {"--out", args.out});
  const int status = run_plot_script(*script, script_args);
  if (status == 127) throw std::runtime_error("cannot start " + python_interpreter());
  return status == 0 ? 0 : status == 2 ? 2 : 1;
}

}  // namespace

void add_plot_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand("plot", "Draw every figure of a finished sweep into DIR/plots/ (matplotlib)");
  cmd->add_option("dir", args->dir, "Sweep output folder")->required();
  cmd->add_option("--out", args->out, "Folder for the figures (default DIR/plots)");
  cmd->add_option("--format", args->format, "svg, png or pdf (default png)");
  cmd->callback([args, &exit_status] { exit_status = guarded("plot", [&] { return plot_command(*args); }); });
}

}  // namespace clogmap::cli
