#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sweep/results/figure.hpp"

namespace sweep::results {
namespace fs = std::filesystem;

std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string gnuplot_text(const std::string& text) {
  std::string escaped;
  for (char c : text) {
    if (c == '_' || c == '^' || c == '@' || c == '&' || c == '~' || c == '{' || c == '}' ||
        c == '\\')
      escaped += '\\';
    escaped += c;
  }
  return gnuplot_quote(escaped);
}

std::string gnuplot_number(double x) {
  if (!std::isfinite(x)) return "NaN";
  std::ostringstream out;
  out.precision(10);
  out << x;
  return out.str();
}

std::string display_number(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  std::ostringstream out;
  out.precision(digits);
  out << x;
  return out.str();
}

std::string log_scale_if_wide(const std::string& axis, const std::vector<double>& values) {
  double lo = 0, hi = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    if (v <= 0) return "";  // a logarithmic axis cannot show it
    lo = lo == 0 ? v : std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo > 0 && hi / lo >= 10)) return "";
  std::vector<double> distinct;
  for (double v : values)
    if (std::isfinite(v) && std::find(distinct.begin(), distinct.end(), v) == distinct.end())
      distinct.push_back(v);
  return "set logscale " + axis + "\n" + (distinct.size() <= 12 ? tics_at(axis, distinct) : "");
}

std::string fitted_log_axis(const std::string& axis, const std::vector<double>& values) {
  double lo = 0, hi = 0;
  for (double v : values)
    if (std::isfinite(v) && v > 0) {
      lo = lo == 0 ? v : std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!(lo > 0)) return "";
  const double from = lo / 1.25, to = hi * 1.25;
  std::string text =
      "set " + axis + "range [" + gnuplot_number(from) + ":" + gnuplot_number(to) + "]\n";
  if (to / from >= 10) return text;
  // Round tics 1, 2 or 5 times a power of ten apart, about five of them.
  const double raw = (to - from) / 5;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = decade;
  for (double factor : {1.0, 2.0, 5.0, 10.0})
    if (factor * decade >= raw) {
      step = factor * decade;
      break;
    }
  std::vector<double> tics;
  for (double k = std::ceil(from / step); k * step <= to; k += 1)
    tics.push_back(std::stod(display_number(k * step, 6)));
  return text + (tics.empty() ? "" : tics_at(axis, tics));
}

bool geometric(const std::vector<double>& values) {
  std::vector<double> v;
  for (double x : values) {
    if (!std::isfinite(x)) continue;
    if (x <= 0) return false;  // no logarithm
    v.push_back(x);
  }
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  const auto present = [&v](double x) {
    return std::any_of(v.begin(), v.end(), [x](double y) { return std::abs(y / x - 1) <= 0.02; });
  };
  // A progression from the smallest to the largest value in k steps, every term present
  // (refinement may have added values between the terms).
  for (std::size_t k = 2; k < v.size(); ++k) {
    const double ratio = std::pow(v.back() / v.front(), 1.0 / static_cast<double>(k));
    if (ratio < 1.05) break;
    bool all = true;
    for (std::size_t j = 1; j < k && all; ++j)
      all = present(v.front() * std::pow(ratio, static_cast<double>(j)));
    if (all) return true;
  }
  return false;
}

std::string tics_at(const std::string& axis, std::vector<double> values) {
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  std::string tics = "set " + axis + "tics (";
  for (std::size_t i = 0; i < values.size(); ++i)
    tics += (i ? ", " : "") + gnuplot_number(values[i]);
  return tics + ")\n";
}

std::string extension(ImageFormat format) {
  switch (format) {
    case ImageFormat::png:
      return "png";
    case ImageFormat::pdf:
      return "pdf";
    case ImageFormat::svg:
      break;
  }
  return "svg";
}

std::optional<ImageFormat> image_format(const std::string& name) {
  for (ImageFormat format : {ImageFormat::svg, ImageFormat::png, ImageFormat::pdf})
    if (extension(format) == name) return format;
  return std::nullopt;
}

std::string find_gnuplot() {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::stringstream folders(path);
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    if (folder.empty()) continue;
    const fs::path candidate = fs::path(folder) / "gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

FigureWriter::FigureWriter(std::string folder, ImageFormat format, std::string gnuplot)
    : folder_(std::move(folder)), format_(format), gnuplot_(std::move(gnuplot)) {}

std::string FigureWriter::image_file(const Figure& figure) const {
  return figure.name + "." + extension(format_);
}

std::string FigureWriter::script_text(const Figure& figure) const {
  std::ostringstream gp;
  gp << "# " << figure.title << "\n"
     << "# Regenerated by `sweep plot` from the results database; the SQL is in README.md.\n"
     << "# Data: " << figure.name << ".dat, one block per curve (blocks separated by two blank "
     << "lines, `index N`).\n";
  // Enhanced text: labels are typeset (subscripts, superscripts, Greek in UTF-8).
  gp << "set encoding utf8\n";
  if (format_ == ImageFormat::png)
    gp << "set terminal pngcairo size 1000,750 enhanced font 'Sans,11'\n";
  else if (format_ == ImageFormat::pdf)
    gp << "set terminal pdfcairo size 6in,4.5in enhanced font 'Sans,9'\n";
  else
    gp << "set terminal svg size 900,675 enhanced font 'Sans,12' background rgb 'white'\n";
  gp << "set output " << gnuplot_quote(image_file(figure)) << "\n"
     << "data = " << gnuplot_quote(figure.name + ".dat") << "\n"
     << "set datafile missing 'NaN'\n"
     << "set grid lc rgb '#dddddd'\n"
     << "set key box opaque\n"
     << "set title " << gnuplot_text(figure.title) << "\n"
     << figure.gnuplot;
  if (!figure.gnuplot.empty() && figure.gnuplot.back() != '\n') gp << "\n";
  gp << "unset output\n";
  return gp.str();
}

namespace {

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw ResultsError(file.string() + ": cannot write");
}

std::string data_text(const Figure& figure) {
  std::ostringstream out;
  for (std::size_t i = 0; i < figure.series.size(); ++i) {
    const DataSeries& s = figure.series[i];
    if (i > 0) out << "\n\n";
    out << "# index " << i << ": " << s.title << "\n#";
    for (const std::string& c : s.columns) out << " " << c;
    out << "\n";
    // An empty block would shift every later index: keep a placeholder row.
    if (s.rows.empty()) {
      for (std::size_t c = 0; c < std::max<std::size_t>(1, s.columns.size()); ++c)
        out << (c ? " " : "") << "NaN";
      out << "\n";
    }
    for (const std::vector<double>& row : s.rows) {
      for (std::size_t c = 0; c < row.size(); ++c) out << (c ? " " : "") << gnuplot_number(row[c]);
      out << "\n";
    }
  }
  return out.str();
}

// gnuplot's output goes through a pipe into a string (for the error message); the child
// changes to the figure's folder so that the script's relative paths hold.
RenderOutcome run_gnuplot(const std::string& gnuplot, const std::string& folder,
                          const std::string& script) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return {false, "cannot create a pipe for gnuplot"};
  std::string program = gnuplot, script_arg = script;
  std::vector<char*> argv = {program.data(), script_arg.data(), nullptr};
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    return {false, "cannot start gnuplot (fork failed)"};
  }
  if (pid == 0) {
    ::dup2(pipe_fds[1], STDOUT_FILENO);
    ::dup2(pipe_fds[1], STDERR_FILENO);
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    const int null_in = ::open("/dev/null", O_RDONLY);
    if (null_in >= 0) ::dup2(null_in, STDIN_FILENO);
    if (::chdir(folder.c_str()) != 0) ::_exit(126);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  std::string output;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(pipe_fds[0], buffer, sizeof buffer);
    if (n > 0) {
      output.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {true, output};
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return {false, gnuplot + ": cannot run"};
  return {false, output.empty() ? "gnuplot failed" : output};
}

}  // namespace

RenderOutcome FigureWriter::write(const Figure& figure) const {
  std::error_code error;
  fs::create_directories(folder_, error);
  if (error) throw ResultsError(folder_ + ": cannot create the folder: " + error.message());
  write_text(fs::path(folder_) / (figure.name + ".dat"), data_text(figure));
  const std::string script = figure.name + ".gp";
  write_text(fs::path(folder_) / script, script_text(figure));
  if (gnuplot_.empty()) return {false, "gnuplot not found"};
  // A stale image from an earlier run must not pass for this one.
  fs::remove(fs::path(folder_) / image_file(figure), error);
  RenderOutcome outcome = run_gnuplot(gnuplot_, folder_, script);
  if (outcome.rendered && !fs::exists(fs::path(folder_) / image_file(figure)))
    return {false, "gnuplot wrote no " + image_file(figure) + ": " + outcome.message};
  return outcome;
}

}  // namespace sweep::results
