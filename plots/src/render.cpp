#include "shipstab/plots/render.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "shipstab/vessel_io.h"

extern char** environ;

#ifndef SHIPSTAB_VERSION
#define SHIPSTAB_VERSION "unknown"
#endif

namespace shipstab::plots {

namespace fs = std::filesystem;

std::string_view shipstab_version() {
  return SHIPSTAB_VERSION;
}

std::string_view to_string(RenderStatus status) {
  switch (status) {
    case RenderStatus::kRendered:
      return "rendered";
    case RenderStatus::kSkipped:
      return "skipped";
    case RenderStatus::kGnuplotMissing:
      return "gnuplot missing";
    case RenderStatus::kFailed:
      return "failed";
    case RenderStatus::kInvalid:
      return "invalid";
  }
  return "?";
}

std::optional<fs::path> find_gnuplot(const std::string& path_env) {
  std::size_t start = 0;
  while (start <= path_env.size()) {
    auto colon = path_env.find(':', start);
    if (colon == std::string::npos) colon = path_env.size();
    const std::string dir = path_env.substr(start, colon - start);
    start = colon + 1;
    if (dir.empty()) continue;  // an empty entry would mean ".": not searched on purpose
    const fs::path candidate = fs::path(dir) / "gnuplot";
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  return std::nullopt;
}

std::optional<fs::path> find_gnuplot() {
  const char* path = std::getenv("PATH");
  return find_gnuplot(path == nullptr ? std::string{} : std::string{path});
}

namespace {

std::string quote(std::string_view text) {  // gnuplot single-quoted string: ' doubles
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'')
      out += "''";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  out += "'";
  return out;
}

std::string number(double value) {
  return fmt::format("{}", value);
}

void append_block(std::string& out, const std::string& header, const std::vector<double>& x,
                  const std::vector<double>& y) {
  out += "# " + header + "\n";
  bool gap = false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      if (!gap) out += "\n";  // one blank line: gnuplot breaks the line here
      gap = true;
      continue;
    }
    gap = false;
    out += fmt::format("{} {}\n", number(x[i]), number(y[i]));
  }
  out += "\n\n";
}

const char* kPalette[] = {"#0072bd", "#d95319", "#2e8b57", "#7e2f8e",
                          "#c0a000", "#4dbeee", "#a2142f", "#555555"};
constexpr int kPaletteSize = 8;

}  // namespace

std::string data_text(const Figure& figure) {
  std::string out = fmt::format(
      "# {}.dat — data of figure '{}' (shipstab {}).\n"
      "# Blocks are separated by two blank lines; gnuplot 'index k' selects block k.\n\n",
      figure.name, figure.title, shipstab_version());
  int block = 0;
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const Panel& panel = figure.panels[p];
    for (const Series& s : panel.series) {
      append_block(out,
                   fmt::format("block {}: panel {} '{}', series '{}'; columns: {} | {}", block, p,
                               panel.title, s.title, panel.x_label, panel.y_label),
                   s.x, s.y);
      ++block;
    }
    if (panel.map) {
      const MapData& m = *panel.map;
      out += fmt::format("# block {}: panel {} map; columns: {} | {} | {}\n", block, p,
                         panel.x_label, panel.y_label, m.z_label);
      for (std::size_t j = 0; j < m.y.size(); ++j) {
        for (std::size_t i = 0; i < m.x.size(); ++i) {
          const double z = m.z[j * m.x.size() + i];
          out += fmt::format("{} {} {}\n", number(m.x[i]), number(m.y[j]),
                             std::isfinite(z) ? number(z) : std::string("NaN"));
        }
        out += "\n";
      }
      out += "\n";
      ++block;
    }
  }
  return out;
}

std::string script_text(const Figure& figure) {
  std::string s;
  s += fmt::format("# {}.gp — {}\n", figure.name, figure.title);
  s += fmt::format(
      "# Written by shipstab {}. Standalone: run `gnuplot {}.gp` in this folder to re-create\n"
      "# {}.png and {}.svg from {}.dat (edit freely). png_out, svg_out and data can be preset\n"
      "# with gnuplot -e \"png_out='other.png'\".\n",
      shipstab_version(), figure.name, figure.name, figure.name, figure.name);
  s += fmt::format("if (!exists(\"png_out\")) png_out = {}\n", quote(figure.name + ".png"));
  s += fmt::format("if (!exists(\"svg_out\")) svg_out = {}\n", quote(figure.name + ".svg"));
  s += fmt::format("if (!exists(\"data\")) data = {}\n", quote(figure.name + ".dat"));
  s += "set encoding utf8\n";
  for (int k = 0; k < kPaletteSize; ++k)
    s += fmt::format("set linetype {} lc rgb '{}' lw 2 pt 7\n", k + 1, kPalette[k]);
  s += "set palette defined (-1 '#3b6fb6', 0 '#ffffff', 1 '#c0392b')\n";
  const int rows = (static_cast<int>(figure.panels.size()) + figure.columns - 1) / figure.columns;
  s += "do for [pass = 1:2] {\n";
  s += fmt::format(
      "  if (pass == 1) {{ set terminal pngcairo noenhanced size {},{} font 'Sans,10'; "
      "set output png_out }}\n",
      figure.width, figure.height);
  s += fmt::format(
      "  if (pass == 2) {{ set terminal svg noenhanced size {},{} font 'Sans,10' "
      "background '#ffffff'; set output svg_out }}\n",
      figure.width, figure.height);
  s += fmt::format("  set multiplot layout {},{} title {}\n", rows, figure.columns,
                   quote(figure.title));
  int block = 0;
  for (const Panel& panel : figure.panels) {
    s += "  # --- panel " + quote(panel.title) + "\n";
    s += "  unset label; unset arrow; unset colorbox; set grid; set size noratio\n";
    s += fmt::format("  set title {}\n  set xlabel {}\n  set ylabel {}\n", quote(panel.title),
                     quote(panel.x_label), quote(panel.y_label));
    s += fmt::format("  set key {} box opaque\n", panel.legend_position);
    auto bound = [](const std::optional<double>& v) { return v ? number(*v) : std::string("*"); };
    s += fmt::format("  set xrange [{}:{}]\n  set yrange [{}:{}]\n", bound(panel.x_min),
                     bound(panel.x_max), bound(panel.y_min), bound(panel.y_max));
    if (panel.equal_axes) s += "  set size ratio -1\n";
    s += panel.log_y ? "  set logscale y\n" : "  unset logscale y\n";
    int label = 1;
    for (const VerticalLine& v : panel.vertical_lines) {
      s += fmt::format(
          "  set arrow from first {0}, graph 0 to first {0}, graph 1 nohead lc rgb '#333333' "
          "lw 1.5 dt {1} front\n",
          number(v.x), v.dashed ? 2 : 1);
      if (!v.label.empty())
        s += fmt::format("  set label {} {} at first {}, graph 0.96 left offset 0.5,0 front\n",
                         label++, quote(v.label), number(v.x));
    }
    for (const Marker& m : panel.markers)
      s += fmt::format(
          "  set label {} {} at first {}, first {} point pt 6 ps 2 lc rgb '#000000' offset "
          "1,1 front\n",
          label++, quote(m.label), number(m.x), number(m.y));
    std::vector<std::string> items;
    int color = 0;
    int map_block = -1;
    for (const Series& ser : panel.series) {
      const int this_block = block++;
      if (ser.x.empty()) continue;
      const int lt = ser.color > 0 ? ser.color : (color++ % kPaletteSize) + 1;
      std::string with;
      switch (ser.style) {
        case Style::kSolid:
          with = fmt::format("lines lt {} dt 1 lw {}", lt, number(ser.line_width));
          break;
        case Style::kDashed:
          with = fmt::format("lines lt {} dt 2 lw {}", lt, number(ser.line_width));
          break;
        case Style::kPoints:
          with = fmt::format("points lt {} pt 7 ps {}", lt, number(ser.point_size));
          break;
        case Style::kLinePoints:
          with = fmt::format("linespoints lt {} dt 1 lw {} pt 7 ps {}", lt, number(ser.line_width),
                             number(ser.point_size));
          break;
      }
      items.push_back(
          fmt::format("data index {} using 1:2 with {} {}", this_block, with,
                      ser.title.empty() ? std::string("notitle") : "title " + quote(ser.title)));
    }
    if (panel.map) {
      map_block = block++;
      const MapData& m = *panel.map;
      s += "  set colorbox\n";
      s += fmt::format("  set cblabel {}\n", quote(m.z_label));
      if (m.z_abs_max > 0)
        s += fmt::format("  set cbrange [{}:{}]\n", number(-m.z_abs_max), number(m.z_abs_max));
      else
        s += "  set cbrange [*:*]\n";
      items.insert(items.begin(),
                   fmt::format("data index {} using 1:2:3 with image notitle", map_block));
    }
    if (items.empty()) {  // an empty panel still renders, and says so
      s += "  set label 'no data' at graph 0.5, graph 0.5 center\n";
      s += "  set xrange [0:1]\n  set yrange [0:1]\n";
      items.push_back("2 notitle");
    }
    s += "  plot ";
    for (std::size_t i = 0; i < items.size(); ++i) s += (i == 0 ? "" : ", \\\n       ") + items[i];
    s += "\n";
  }
  s += "  unset multiplot\n  set output\n}\n";
  return s;
}

namespace {

struct Running {
  pid_t pid{-1};
  std::size_t index{0};
  fs::path png_tmp, svg_tmp, log_tmp;
};

std::string last_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty() && line.find_first_not_of(" \t^") != std::string::npos) last = line;
  return last;
}

std::uintmax_t size_or_zero(const fs::path& p) {
  std::error_code ec;
  const auto n = fs::file_size(p, ec);
  return ec ? 0 : n;
}

}  // namespace

RenderSummary render_figures(const std::vector<Figure>& figures, const fs::path& dir,
                             const RenderOptions& options) {
  std::signal(SIGPIPE, SIG_IGN);
  const auto t0 = std::chrono::steady_clock::now();
  RenderSummary summary;
  summary.figures.resize(figures.size());
  if (options.run_gnuplot) summary.gnuplot = options.gnuplot ? options.gnuplot : find_gnuplot();
  const bool have_gnuplot = options.run_gnuplot && summary.gnuplot.has_value();

  std::vector<std::size_t> to_run;
  for (std::size_t i = 0; i < figures.size(); ++i) {
    const Figure& f = figures[i];
    FigureOutput& out = summary.figures[i];
    out.name = f.name;
    std::string why;
    if (!f.is_valid(&why)) {
      out.status = RenderStatus::kInvalid;
      out.message = why;
      ++summary.failed;
      continue;
    }
    out.dat = dir / (f.name + ".dat");
    out.gp = dir / (f.name + ".gp");
    write_file_atomically(out.dat, data_text(f));  // throws InvalidInput if dir is unwritable
    write_file_atomically(out.gp, script_text(f));
    if (!options.run_gnuplot) {
      out.status = RenderStatus::kSkipped;
      out.message = "plots disabled (--no-plots)";
    } else if (!have_gnuplot) {
      out.status = RenderStatus::kGnuplotMissing;
      out.message = "gnuplot not found on PATH";
    } else {
      to_run.push_back(i);
    }
  }

  const int jobs = std::max(1, options.jobs);
  std::vector<Running> running;
  std::size_t next = 0;
  const std::string tag = std::to_string(::getpid());
  auto finish = [&](const Running& r, int wstatus) {
    FigureOutput& out = summary.figures[r.index];
    const Figure& f = figures[r.index];
    const bool exited_ok = WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0;
    out.exit_code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
    std::error_code ec;
    if (exited_ok && size_or_zero(r.png_tmp) > 0 && size_or_zero(r.svg_tmp) > 0) {
      out.png = dir / (f.name + ".png");
      out.svg = dir / (f.name + ".svg");
      fs::rename(r.png_tmp, out.png, ec);
      if (!ec) fs::rename(r.svg_tmp, out.svg, ec);
      if (ec) {
        out.status = RenderStatus::kFailed;
        out.message = fmt::format("cannot rename the rendered figure: {}", ec.message());
        out.png.clear();
        out.svg.clear();
      } else {
        out.status = RenderStatus::kRendered;
        ++summary.rendered;
      }
    } else {
      out.status = RenderStatus::kFailed;
      const std::string err = last_line(r.log_tmp);
      out.message = fmt::format("gnuplot exited with status {}{}{}", out.exit_code,
                                err.empty() ? "" : ": ", err);
    }
    if (out.status != RenderStatus::kRendered) ++summary.failed;
    fs::remove(r.png_tmp, ec);
    fs::remove(r.svg_tmp, ec);
    fs::remove(r.log_tmp, ec);
  };

  while (next < to_run.size() || !running.empty()) {
    while (next < to_run.size() && static_cast<int>(running.size()) < jobs) {
      const std::size_t i = to_run[next++];
      const Figure& f = figures[i];
      Running r;
      r.index = i;
      r.png_tmp = dir / fmt::format(".{}.png.tmp{}", f.name, tag);
      r.svg_tmp = dir / fmt::format(".{}.svg.tmp{}", f.name, tag);
      r.log_tmp = dir / fmt::format(".{}.log.tmp{}", f.name, tag);
      const std::string assign =
          fmt::format("png_out={}; svg_out={}", quote(r.png_tmp.filename().string()),
                      quote(r.svg_tmp.filename().string()));
      const std::string gp_name = f.name + ".gp";
      const std::string prog = summary.gnuplot->string();
      std::vector<std::string> args{prog, "-e", assign, gp_name};
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      posix_spawn_file_actions_t fa;
      posix_spawn_file_actions_init(&fa);
      posix_spawn_file_actions_addchdir_np(&fa, dir.c_str());
      posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
      posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
      posix_spawn_file_actions_addopen(&fa, 2, r.log_tmp.filename().c_str(),
                                       O_WRONLY | O_CREAT | O_TRUNC, 0644);
      pid_t pid = -1;
      const int rc = ::posix_spawn(&pid, prog.c_str(), &fa, nullptr, argv.data(), environ);
      posix_spawn_file_actions_destroy(&fa);
      if (rc != 0) {
        FigureOutput& out = summary.figures[i];
        out.status = RenderStatus::kFailed;
        out.message = fmt::format("cannot start {}: {}", prog, std::strerror(rc));
        ++summary.failed;
        continue;
      }
      ++summary.processes;
      r.pid = pid;
      running.push_back(r);
    }
    if (running.empty()) break;
    int wstatus = 0;
    const pid_t done = ::waitpid(-1, &wstatus, 0);
    if (done < 0) {
      if (errno == EINTR) continue;
      for (const Running& r : running) {  // cannot wait: treat the rest as failed
        ::waitpid(r.pid, &wstatus, 0);
        finish(r, wstatus);
      }
      running.clear();
      break;
    }
    for (std::size_t k = 0; k < running.size(); ++k)
      if (running[k].pid == done) {
        finish(running[k], wstatus);
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
        break;
      }
  }

  if (!options.run_gnuplot)
    summary.message = "plots disabled (--no-plots): tables, .dat and .gp written";
  else if (!have_gnuplot)
    summary.message =
        "gnuplot not found on PATH: no PNG/SVG figures; tables, .dat and .gp written (install "
        "gnuplot-nox and run `gnuplot NAME.gp`)";
  else
    summary.message = fmt::format("{} of {} figures rendered with {} ({} failed)", summary.rendered,
                                  figures.size(), summary.gnuplot->string(), summary.failed);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace shipstab::plots
