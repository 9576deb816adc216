// tide: the command line (contract.md). Exit status: 0 success, 2 bad input, 3 the simulation
// failed, 130 a run interrupted by SIGINT / SIGTERM (after writing a checkpoint), 1 anything
// unexpected.

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "apps/bench.h"
#include "apps/bench_solvers.h"
#include "apps/find_program.h"
#include "apps/name_suggestion.h"
#include "apps/png_file.h"
#include "apps/run_scene.h"
#include "apps/scene_config.h"
#include "apps/stats_plot.h"
#include "apps/study.h"
#include "apps/video.h"
#include "apps/viewer.h"
#include "core/error.h"
#include "grids/grid_factory.h"
#include "solvers/linear_solver_registry.h"

namespace {

using tide::InputError;

constexpr const char* kMainHelp = R"(tide: 2D liquid simulation with PIC, FLIP and APIC on a MAC grid

usage:
  tide run SCENE.yaml [options]     run a scene and write its output directory
  tide run --schema                 print every scene key with type, unit and default
  tide bench SCENE.yaml [options]   time a scene at several thread counts, per stage
  tide bench-solvers [options]      time every linear solver on dam-break and tank systems
  tide plot DIR [options]           draw DIR/stats.csv of a run as DIR/plot.png
  tide study [options]              speed against error over the validation cases
  tide view SCENE.yaml [options]    watch and steer a scene live in a window
  tide solvers                      list the registered linear solvers
  tide grids                        list the registered grid types
  tide CMD --help                   the options of CMD

exit status: 0 success, 2 bad input, 3 the simulation failed, 130 interrupted (tide run),
  1 anything else (an internal error; tide view without a display)
)";

constexpr const char* kRunHelp = R"(usage: tide run SCENE.yaml [options]

options:
  --out DIR               output directory (default: output.dir of the scene)
  --frames N              frames to simulate after the initial one (time.frames)
  --threads N             worker threads (threads); 0 = all cores, or one while one is
                          measured faster (a busy machine: now and then a few frames try it)
  --set KEY=VALUE         override any scene key by its dotted path, VALUE in YAML syntax,
                          e.g. --set domain.resolution=[128,128] --set method.transfer=pic
                          (repeatable; applied in order, before the flags above)
  --particle-format F     vtp | csv | none (output.particle_format)
  --render F              png | none (output.render): png writes DIR/frames/NNNNN.png
                          (size: --set output.render_width=PX, default 800)
  --video FILE            FILE.mp4 or FILE.gif assembled from the frames by ffmpeg after the
                          run (implies --render png; without ffmpeg the run still succeeds
                          and says how to get it)
  --quiet                 no progress on stderr
  --force                 replace the run already in the output directory (its scene.yaml,
                          stats.csv, particle files, frames and checkpoints are deleted first)
  --schema                print every scene key and exit

usage: tide run --resume DIR [--frames N] [--threads N] [--quiet]
  continues the run in DIR from its newest good checkpoint (DIR/checkpoints/NNNNN.ckpt), with
  DIR/scene.yaml as it is: the frames after the checkpoint come out bit-for-bit as in an
  uninterrupted run. --frames N runs to frame N instead of the scene's time.frames (not
  before the newest frame DIR holds: a resume never shortens a run).

writes DIR/scene.yaml (the resolved scene), DIR/stats.csv (one row per frame) and
DIR/particles/NNNNN.vtp (or .csv) for every output.every-th frame, frame 0 the initial state;
with --render png also DIR/frames/NNNNN.png for the same frames; with output.checkpoint_every
N, DIR/checkpoints/NNNNN.ckpt every N frames (the newest two are kept). An output directory
that is not empty is refused unless --force or --resume.

Ctrl-C (SIGINT) or SIGTERM: the current frame is finished and written with a checkpoint, and
tide exits with status 130; a second Ctrl-C stops at once.
)";

constexpr const char* kBenchHelp = R"(usage: tide bench SCENE.yaml [options]

Runs the scene once per thread count without writing output and prints milliseconds per
substep of each stage, the total, and speed-ups against the first thread count.

options:
  --threads LIST          comma-separated thread counts, each >= 1 (default 1,2; unlike
                          tide run, no 0: a comparison names its counts)
  --frames N              frames per run (default: time.frames of the scene)
  --set KEY=VALUE         override a scene key (repeatable)
  --json FILE             also write the results as JSON
  --resolutions LIST      instead: run at each grid width in LIST (comma-separated; the height
                          keeps the scene's aspect ratio) at the first thread count, and print
                          the time per substep against the cell count with its fitted exponent
)";

constexpr const char* kBenchSolversHelp = R"(usage: tide bench-solvers [options]

Times every registered linear solver (or those of --solvers) on two pressure systems per size:
the dam break of configs/dam_break.yaml at t = 0.5 s (its 200^2 level set and velocity
interpolated onto the size, plus a gravity substep) and a tank full to 95% of its height with
the right-hand side of a random velocity field. Each solver solves each system twice from a
zero guess; printed: iterations, the first call's setup ms (a new sparsity pattern: CHOLMOD's
symbolic analysis, first use of work arrays), then setup ms, solve ms and the final relative
residual of the second call (the steady state of a running simulation).

options:
  --sizes LIST            cells per side, comma-separated (default 200,512,1024)
  --solvers LIST          solver names, comma-separated (default: all registered)
  --tolerance T           relative residual (default 1e-6)
  --threads N             worker threads, 0 = all cores (default 0)
  --source DIR            where configs/ is (default: the working directory)
)";

constexpr const char* kStudyHelp = R"(usage: tide study [options]

Runs the validation cases (apps/validation/: Martin & Moyce dam break, resting pool,
Taylor-Green vortex viscous and inviscid, spin-down, pressure Poisson convergence with a free
surface and with a solid, volume over the seed's scenes), each at a baseline and with one
setting swept at a time (resolution, transfer, pressure solver, tolerance, CFL, threads,
seeding), and writes DIR/study.csv, DIR/study.md, DIR/cases.csv, DIR/series/run_N.csv and
PNG plots (error against wall time with the Pareto front per case and seeding, convergence
with fitted orders) drawn by apps/study_plots.py with matplotlib. An earlier study's files of
these names in DIR are removed once the first run is done.

options:
  --cases LIST            comma-separated, some of: martin_moyce, resting_pool, taylor_green,
                          taylor_green_inviscid, spin_down, poisson_free_surface,
                          poisson_solid, volume (every volume scene) or one of them:
                          volume_dam_break, volume_dam_break_viscous,
                          volume_double_dam_break, volume_water_drop (default: all)
  --quick                 fewer and smaller runs (all cases: about 35 s on 2 cores with
                          nothing else running; the full study about 9 minutes)
  --out DIR               output directory (default out/study)
  --source DIR            where configs/, tests/data/ and apps/study_plots.py are
                          (default: the working directory)
  --python PATH           the Python with matplotlib (default /usr/bin/python3); "" skips
                          the plots
)";

// "a,b,c" -> {"a", "b", "c"}.
std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    items.push_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  return items;
}
constexpr const char* kPlotHelp = R"(usage: tide plot DIR [options]

Draws DIR/stats.csv (written by tide run) as one PNG of six panels against simulated time:
kinetic, potential and total energy [J/m]; fluid volume drift [% of frame 0]; substeps per
frame; pressure iterations per frame; the largest relative pressure residual of each frame
(log axis); wall time per stage [ms per frame].

options:
  --out FILE              the PNG to write (default DIR/plot.png)
  --width PX              image width in pixels, 400..8192 (default 1200)
)";

constexpr const char* kViewHelp = R"(usage: tide view SCENE.yaml [options]

Opens a window (GLFW, OpenGL 3, Dear ImGui) that runs the scene live: play, pause, single
step, reset; a scene picker over the scene's folder; viscosity, PIC/FLIP and the FLIP ratio,
CFL, gravity, the pressure solver and the resolution (restarts the scene); colour by speed,
pressure or vorticity; per-stage timings and the frame rate. Drag in the picture to push the
fluid, click to drop a disc of liquid.

options:
  --set KEY=VALUE         override a scene key (repeatable), as for tide run
  --threads N             worker threads, 0 = all cores
  --frames N              advance exactly N frames without vsync, print the frame rate, close
  --screenshot FILE.png   with --frames: save the window as PNG after the last frame
  --window WxH            window size in pixels (default 1280x800)

Headless (no display), e.g. for tests: xvfb-run -a -s "-screen 0 1280x800x24" \
  tide view SCENE.yaml --frames 60 --screenshot shot.png
)";

constexpr const char* kSolversHelp = R"(usage: tide solvers

Lists the registered linear solvers, one a line: the name (the value of
solver.pressure.linear_solver and solver.viscosity.linear_solver), what it is, and the
parameters it declares (scene keys solver.*.NAME.PARAMETER) with their defaults. Takes no
options; tide run --schema gives each parameter's type and range.
)";

constexpr const char* kGridsHelp = R"(usage: tide grids

Lists the registered grid types, one a line: the name (the value of domain.grid) and what it
is; a type that does not implement the whole grid interface yet is listed too, marked "not
implemented yet". Takes no options.
)";

// An integer >= min_value; a flag that sets a scene key names it in the error, as a --set
// would ("--frames 0: time.frames: expected an integer >= 1").
int parse_int(std::string_view flag, std::string_view text, int min_value,
              std::string_view key = {}) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < min_value)
    throw InputError(std::string(flag) + " " + std::string(text) + ": " +
                     (key.empty() ? std::string() : std::string(key) + ": ") +
                     "expected an integer >= " + std::to_string(min_value));
  return value;
}

// A comma-separated list of integers >= min_value.
std::vector<int> parse_int_list(std::string_view flag, const std::string& list, int min_value,
                                std::string_view key = {}) {
  std::vector<int> values;
  for (const std::string& item : split_list(list))
    values.push_back(parse_int(flag, item, min_value, key));
  return values;
}

// A YAML single-quoted scalar holding `text` literally (only ' needs doubling there).
std::string yaml_literal(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// An option no branch took: exit 2 naming it, with the nearest valid one.
[[noreturn]] void unknown_option(const std::string& command, const std::string& option,
                                 const std::vector<std::string>& valid) {
  const std::string near = tide::closest_name(option, valid);
  throw InputError(command + ": unknown option '" + option + "'" +
                   (near.empty() ? std::string() : "; did you mean '" + near + "'?") + " (see " +
                   command + " --help)");
}

struct Args {
  std::vector<std::string> words;
  std::size_t next = 0;
  bool done() const { return next >= words.size(); }
  const std::string& peek() const { return words[next]; }
  std::string take_value(const std::string& flag) {
    if (next >= words.size()) throw InputError(flag + ": missing value");
    return words[next++];
  }
};

int cmd_run(Args& args) {
  std::optional<std::string> scene, resume;
  std::vector<std::string> overrides;
  // The flags that stand for an override, and the text each was typed as (errors name the flag).
  std::vector<std::string> flag_overrides, flag_origins;
  auto flag_override = [&](const std::string& flag, const std::string& typed,
                           const std::string& override_text) {
    flag_overrides.push_back(override_text);
    flag_origins.push_back(flag + " " + typed);
  };
  std::vector<std::string> changing;  // flags that would change a resumed run
  bool force = false;
  tide::RunOptions options;
  options.handle_interrupts = true;
  while (!args.done()) {
    const std::string a = args.words[args.next++];
    if (a == "--help" || a == "-h") {
      std::cout << kRunHelp;
      return 0;
    } else if (a == "--schema") {
      // The schema is the same for every scene: a word beside it would be silently dropped.
      for (std::size_t i = 1; i < args.words.size(); ++i)  // words[0] is "run"
        if (args.words[i] != "--schema")
          throw InputError("tide run --schema: takes no other argument ('" + args.words[i] +
                           "'); it prints every key of every scene");
      std::cout << tide::scene_schema_text();
      return 0;
    } else if (a == "--resume") {
      resume = args.take_value(a);
    } else if (a == "--force") {
      force = true;
    } else if (a == "--out") {
      changing.push_back(a);
      const std::string v = args.take_value(a);
      flag_override(a, v, "output.dir=" + yaml_literal(v));
    } else if (a == "--frames") {
      const std::string v = args.take_value(a);
      flag_override(a, v, "time.frames=" + std::to_string(parse_int(a, v, 1, "time.frames")));
    } else if (a == "--threads") {
      const std::string v = args.take_value(a);
      flag_override(a, v, "threads=" + std::to_string(parse_int(a, v, 0, "threads")));
    } else if (a == "--particle-format") {
      changing.push_back(a);
      const std::string v = args.take_value(a);
      flag_override(a, v, "output.particle_format=" + yaml_literal(v));
    } else if (a == "--render") {
      changing.push_back(a);
      const std::string v = args.take_value(a);
      flag_override(a, v, "output.render=" + yaml_literal(v));
    } else if (a == "--video") {
      changing.push_back(a);
      options.video = args.take_value(a);
      (void)tide::video_format(*options.video, "--video");  // bad names fail before the run
    } else if (a == "--set") {
      changing.push_back(a);
      overrides.push_back(args.take_value(a));
    } else if (a == "--quiet") {
      options.quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      unknown_option("tide run", a, {"--help", "--schema", "--resume", "--force", "--out",
                      "--frames", "--threads", "--particle-format", "--render", "--video", "--set",
                      "--quiet"});
    } else if (scene) {
      throw InputError("tide run: one scene file expected, got '" + *scene + "' and '" + a + "'");
    } else {
      scene = a;
    }
  }
  if (resume) {
    // The run continues as its own DIR/scene.yaml says; only its length and threads may change.
    if (scene)
      throw InputError("tide run --resume " + *resume + ": takes no SCENE.yaml ('" + *scene +
                       "'); the run continues with " + *resume + "/scene.yaml");
    if (!changing.empty())
      throw InputError("tide run --resume: " + changing.front() +
                       " would change the run; only --frames, --threads and --quiet combine with "
                       "--resume");
    if (force) throw InputError("tide run: --force and --resume exclude each other");
    scene = (std::filesystem::path(*resume) / "scene.yaml").string();
    if (!std::filesystem::is_regular_file(*scene))
      throw InputError("--resume " + *resume + ": not a run directory (no scene.yaml)");
    flag_override("--resume", *resume, "output.dir=" + yaml_literal(*resume));
    options.output_mode = tide::OutputDirMode::kResume;
  } else if (force) {
    options.output_mode = tide::OutputDirMode::kForce;
  }
  if (!scene) throw InputError("tide run: missing SCENE.yaml (see tide run --help)");
  std::vector<std::string> origins(overrides.size());  // --set's own: "--set KEY=VALUE"
  overrides.insert(overrides.end(), flag_overrides.begin(), flag_overrides.end());
  origins.insert(origins.end(), flag_origins.begin(), flag_origins.end());
  tide::SceneConfig config = tide::load_scene_config(*scene, overrides, origins);
  if (options.video) config.output.render = tide::RenderFormat::kPng;
  tide::RunSummary summary;
  try {
    summary = tide::run_scene(config, options, std::cerr);
  } catch (const tide::NotImplementedError& e) {  // the grid type's: an operation or a stage
    throw tide::NotImplementedError(config.grid_type_at + ": " + e.what());
  }
  // 128 + SIGINT, the shell's status for Ctrl-C, for SIGTERM as well (issue 6).
  return summary.interrupted != 0 ? 130 : 0;
}

double parse_positive(std::string_view flag, const std::string& text) {
  std::size_t end = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &end);
  } catch (const std::exception&) {
    end = 0;
  }
  if (end != text.size() || !(v > 0.0 && v < 1.0))
    throw InputError(std::string(flag) + " " + text + ": expected a number in (0, 1)");
  return v;
}

int cmd_bench_solvers(Args& args) {
  tide::BenchSolversOptions options;
  while (!args.done()) {
    const std::string a = args.words[args.next++];
    if (a == "--help" || a == "-h") {
      std::cout << kBenchSolversHelp;
      return 0;
    } else if (a == "--sizes") {
      options.sizes.clear();
      for (const std::string& s : split_list(args.take_value(a)))
        options.sizes.push_back(parse_int(a, s, 2));
    } else if (a == "--solvers") {
      options.solvers = split_list(args.take_value(a));
      for (const std::string& s : options.solvers)
        if (tide::linear_solver_summary(s).empty())
          throw InputError(a + ": unknown linear solver '" + s + "' (see tide solvers)");
    } else if (a == "--tolerance") {
      options.tolerance = parse_positive(a, args.take_value(a));
    } else if (a == "--threads") {
      options.threads = parse_int(a, args.take_value(a), 0);
    } else if (a == "--source") {
      options.source_dir = args.take_value(a);
    } else {
      unknown_option("tide bench-solvers", a, {"--help", "--sizes", "--solvers", "--tolerance",
                      "--threads", "--source"});
    }
  }
  tide::run_bench_solvers(options, std::cout);
  return 0;
}

int cmd_study(Args& args) {
  tide::StudyOptions options;
  while (!args.done()) {
    const std::string a = args.words[args.next++];
    if (a == "--help" || a == "-h") {
      std::cout << kStudyHelp;
      return 0;
    } else if (a == "--cases") {
      options.cases = split_list(args.take_value(a));
    } else if (a == "--quick") {
      options.quick = true;
    } else if (a == "--out") {
      options.out_dir = args.take_value(a);
    } else if (a == "--source") {
      options.source_dir = args.take_value(a);
    } else if (a == "--python") {
      // A --python that is not there fails now, not after minutes of runs with a matplotlib
      // hint. (The default, /usr/bin/python3, may be missing: then the plots are skipped with a
      // warning and study.csv and study.md are still written.)
      options.python = args.take_value(a);
      if (!options.python.empty() && !tide::find_program(options.python))
        throw InputError("--python " + options.python + ": no such executable" +
                         (options.python.find('/') == std::string::npos ? " on PATH" : "") +
                         "; expected a Python 3 with matplotlib (Debian: /usr/bin/python3 from "
                         "python3-matplotlib), or --python '' to skip the plots");
    } else {
      unknown_option("tide study", a, {"--help", "--cases", "--quick", "--out", "--source",
                      "--python"});
    }
  }
  tide::run_study(options, std::cerr);
  return 0;
}

int cmd_bench(Args& args) {
  std::optional<std::string> scene;
  std::vector<std::string> overrides;
  std::vector<int> resolutions;
  tide::BenchOptions options;
  while (!args.done()) {
    const std::string a = args.words[args.next++];
    if (a == "--help" || a == "-h") {
      std::cout << kBenchHelp;
      return 0;
    } else if (a == "--threads") {
      options.threads = parse_int_list(a, args.take_value(a), 1, "threads");
    } else if (a == "--resolutions") {
      resolutions = parse_int_list(a, args.take_value(a), 1);
    } else if (a == "--frames") {
      overrides.push_back("time.frames=" +
                          std::to_string(parse_int(a, args.take_value(a), 1, "time.frames")));
    } else if (a == "--set") {
      overrides.push_back(args.take_value(a));
    } else if (a == "--json") {
      options.json = args.take_value(a);
    } else if (!a.empty() && a[0] == '-') {
      unknown_option("tide bench", a, {"--help", "--threads", "--resolutions", "--frames", "--set",
                      "--json"});
    } else if (scene) {
      throw InputError("tide bench: one scene file expected");
    } else {
      scene = a;
    }
  }
  if (!scene) throw InputError("tide bench: missing SCENE.yaml (see tide bench --help)");
  const tide::SceneConfig config = tide::load_scene_config(*scene, overrides);
  try {
    if (!resolutions.empty()) {
      std::vector<tide::SceneConfig> configs;
      for (int nx : resolutions) {
        const long ny = std::max<long>(
            1, std::lround(static_cast<double>(nx) * config.grid.resolution[1] /
                           config.grid.resolution[0]));
        std::vector<std::string> at = overrides;
        at.push_back("domain.resolution=[" + std::to_string(nx) + "," + std::to_string(ny) + "]");
        configs.push_back(tide::load_scene_config(*scene, at));
      }
      tide::run_scaling(configs, options.threads.front(), std::cout);
      return 0;
    }
    tide::run_bench(config, options, std::cout);
  } catch (const tide::NotImplementedError& e) {  // the grid type's: an operation or a stage
    throw tide::NotImplementedError(config.grid_type_at + ": " + e.what());
  }
  return 0;
}

int cmd_plot(Args& args) {
  std::optional<std::string> dir, out;
  int width = 1200;
  while (!args.done()) {
    const std::string a = args.words[args.next++];
    if (a == "--help" || a == "-h") {
      std::cout << kPlotHelp;
      return 0;
    } else if (a == "--out") {
      out = args.take_value(a);
    } else if (a == "--width") {
      width = parse_int(a, args.take_value(a), 400);
      if (width > 8192) throw InputError("--width " + std::to_string(width) + ": expected at most 8192");
    } else if (!a.empty() && a[0] == '-') {
      unknown_option("tide plot", a, {"--help", "--out", "--width"});
    } else if (dir) {
      throw InputError("tide plot: one run directory expected, got '" + *dir + "' and '" + a + "'");
    } else {
      dir = a;
    }
  }
  if (!dir) throw InputError("tide plot: missing DIR, a tide run output directory (see tide plot --help)");
  const std::filesystem::path stats = std::filesystem::path(*dir) / "stats.csv";
  const std::filesystem::path file = out ? std::filesystem::path(*out) : std::filesystem::path(*dir) / "plot.png";
  const tide::Image image = tide::plot_stats(tide::read_stats_csv(stats), stats, width);
  try {
    tide::write_png(file, image);
  } catch (const std::runtime_error& e) {
    throw InputError("--out " + file.string() + ": " + e.what());
  }
  std::cout << "plot: " << file.string() << "\n";
  return 0;
}

int cmd_view(Args& args) {
  tide::ViewerOptions options;
  std::optional<std::string> scene;
  while (!args.done()) {
    const std::string a = args.words[args.next++];
    if (a == "--help" || a == "-h") {
      std::cout << kViewHelp;
      return 0;
    } else if (a == "--set") {
      options.overrides.push_back(args.take_value(a));
    } else if (a == "--threads") {
      options.overrides.push_back("threads=" +
                                  std::to_string(parse_int(a, args.take_value(a), 0, "threads")));
    } else if (a == "--frames") {
      options.frames = parse_int(a, args.take_value(a), 1);
    } else if (a == "--screenshot") {
      options.screenshot = args.take_value(a);
      if (options.screenshot->extension() != ".png")
        throw InputError("--screenshot " + options.screenshot->string() +
                         ": expected a file name ending in .png");
    } else if (a == "--window") {
      const std::string size = args.take_value(a);
      const std::size_t x = size.find('x');
      if (x == std::string::npos)
        throw InputError("--window " + size + ": expected WIDTHxHEIGHT, e.g. 1280x800");
      options.window_width = parse_int(a, std::string_view(size).substr(0, x), 320);
      options.window_height = parse_int(a, std::string_view(size).substr(x + 1), 240);
    } else if (!a.empty() && a[0] == '-') {
      unknown_option("tide view", a, {"--help", "--set", "--threads", "--frames", "--screenshot",
                      "--window"});
    } else if (scene) {
      throw InputError("tide view: one scene file expected, got '" + *scene + "' and '" + a + "'");
    } else {
      scene = a;
    }
  }
  if (!scene) throw InputError("tide view: missing SCENE.yaml (see tide view --help)");
  if (options.screenshot && options.frames == 0)
    throw InputError("--screenshot needs --frames N (the frame after which to take it)");
  options.scene = *scene;
  return tide::run_viewer(options, std::cerr);
}

}  // namespace

int main(int argc, char** argv) {
  // Every substep builds vectors and matrices of the same sizes (megabytes on large grids).
  // glibc would hand blocks above its mmap threshold back to the kernel on free and take them
  // again with fresh, zero-filled pages on the next substep: on the 1024^2 dam break that was
  // 50,000 page faults per frame. Keep freed memory in the heap instead.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  Args args;
  for (int i = 1; i < argc; ++i) args.words.emplace_back(argv[i]);
  try {
    if (args.done())
      throw InputError("missing command; expected one of: run, bench, bench-solvers, plot, "
                       "study, view, solvers, grids (see tide --help)");
    if (args.peek() == "--help" || args.peek() == "-h" || args.peek() == "help") {
      std::cout << kMainHelp;
      return 0;
    }
    const std::string cmd = args.words[args.next++];
    if (cmd == "run") return cmd_run(args);
    if (cmd == "bench") return cmd_bench(args);
    if (cmd == "bench-solvers") return cmd_bench_solvers(args);
    if (cmd == "plot") return cmd_plot(args);
    if (cmd == "study") return cmd_study(args);
    if (cmd == "view") return cmd_view(args);
    if ((cmd == "solvers" || cmd == "grids") && !args.done() &&
        (args.peek() == "--help" || args.peek() == "-h") && args.words.size() == 2) {
      std::cout << (cmd == "solvers" ? kSolversHelp : kGridsHelp);
      return 0;
    }
    if ((cmd == "solvers" || cmd == "grids") && !args.done())
      throw InputError("tide " + cmd + ": takes no argument ('" + args.peek() +
                       "'); it lists every " + (cmd == "solvers" ? "linear solver" : "grid type"));
    if (cmd == "solvers") {
      // One line each: name, summary, and the parameters (scene keys solver.*.NAME.PARAMETER)
      // with their defaults.
      for (std::string_view name : tide::linear_solver_names()) {
        std::cout << name << "\t" << tide::linear_solver_summary(name);
        const auto parameters = tide::linear_solver_parameters(name);
        for (std::size_t i = 0; i < parameters.size(); ++i) {
          const tide::SolverParameter& p = parameters[i];
          std::cout << (i == 0 ? "; parameters: " : ", ") << p.name << " = ";
          if (p.type == tide::SolverParameterType::kBool)
            std::cout << (p.default_value != 0.0 ? "true" : "false");
          else
            std::cout << p.default_value;
        }
        std::cout << "\n";
      }
      return 0;
    }
    if (cmd == "grids") {
      // The names in one column, the registry's summary after them; a type registered as not
      // complete is marked from its flag (grids/README.md), whatever its summary says, before
      // the summary (after it, the mark read as part of the summary's last words).
      std::size_t width = 0;
      for (std::string_view name : tide::grid_type_names()) width = std::max(width, name.size());
      for (std::string_view name : tide::grid_type_names())
        std::cout << name << std::string(width + 2 - name.size(), ' ')
                  << (tide::grid_type_complete(name) ? "" : "(not implemented yet) ")
                  << tide::grid_type_summary(name) << "\n";
      return 0;
    }
    throw InputError("unknown command '" + cmd + "' (see tide --help)");
  } catch (const tide::InputError& e) {
    std::cerr << "tide: error: " << e.what() << "\n";
    return 2;
  } catch (const tide::NotImplementedError& e) {
    std::cerr << "tide: error: " << e.what() << "\n";
    return 2;
  } catch (const tide::SimulationError& e) {
    // A terminal may still hold the progress line: start on a fresh one.
    std::cerr << (isatty(STDERR_FILENO) ? "\n" : "") << "tide: simulation failed: " << e.what()
              << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "tide: internal error: " << e.what() << "\n";
    return 1;
  }
}
