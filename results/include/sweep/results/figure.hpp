#pragma once
// A figure as data + gnuplot commands + the SQL it came from. Builders (one per kind of
// figure) fill it from the database; FigureWriter puts it on disk and renders it.

#include <optional>
#include <string>
#include <vector>

#include "sweep/results/results_database.hpp"

namespace sweep::results {

/// One curve (or point set): a block of the figure's data file, addressed in gnuplot as
/// `data index N` with N its position in Figure::series.
struct DataSeries {
  std::string title;                      ///< legend text, also a comment above the block
  std::vector<std::string> columns;       ///< column names, a comment above the block
  std::vector<std::vector<double>> rows;  ///< NaN is written as a missing value
};

struct Figure {
  std::string name;     ///< file stem: NAME.dat, NAME.gp, NAME.svg
  std::string title;    ///< heading in the README
  std::string caption;  ///< what it shows, for the README
  std::string sql;      ///< the query behind it (parameters as ?1, ?2, ...)
  std::vector<SqlValue> sql_parameters;
  std::vector<DataSeries> series;
  /// gnuplot commands after the terminal and output are set; the data file is the string
  /// variable `data`, e.g. "plot data index 0 using 1:2 with lines".
  std::string gnuplot;
  std::vector<std::string> notes;  ///< extra README lines (fitted exponents, skipped runs)

  std::size_t add_series(DataSeries s) {
    series.push_back(std::move(s));
    return series.size() - 1;
  }
};

/// `text` as a gnuplot single-quoted string (quotes doubled). The terminals typeset enhanced
/// text, so `text` is markup: `C_v`, `C_{v,crit}`, `m^2`, `(R/d)^{-0.6}`, Greek as UTF-8.
std::string gnuplot_quote(const std::string& text);
/// `text` shown as it is on an enhanced-text terminal: what enhanced text reads as markup
/// (_ ^ @ & ~ { } and the backslash) escaped, then quoted. For names from the database
/// (study names, run labels, phases), which must not turn into subscripts.
std::string gnuplot_text(const std::string& text);

/// Number as gnuplot reads it back, NaN for non-finite values.
std::string gnuplot_number(double x);
/// Number for people (legends, README tables): `digits` significant digits, "-" if NaN.
std::string display_number(double x, int digits = 3);
/// "set logscale AXIS\n" when the positive values span a decade or more, else "", and then
/// tics at the values themselves when there are few (a log axis has one or two otherwise).
std::string log_scale_if_wide(const std::string& axis, const std::vector<double>& values);
/// A logarithmic AXIS fitted to the positive values (1.25 times beyond the extremes, not the
/// next decades): "set AXISrange [lo:hi]\n", and when they span less than a decade, tics at
/// round values inside (a log axis would label none there). "" without positive values.
std::string fitted_log_axis(const std::string& axis, const std::vector<double>& values);
/// True when the values (all positive) hold a geometric progression of 3 or more terms from
/// the smallest to the largest (each term within 2%; values between the terms, as a
/// refinement adds, allowed): a grid made with "scale": "log".
bool geometric(const std::vector<double>& values);
/// "set AXIStics (v1, v2, ...)\n" at the distinct values.
std::string tics_at(const std::string& axis, std::vector<double> values);

/// svg: the default; png: pngcairo; pdf: pdfcairo (vector, fonts embedded, for a paper).
enum class ImageFormat { svg, png, pdf };
std::string extension(ImageFormat format);
/// "svg", "png" or "pdf" as a name (the --format option), nullopt for anything else.
std::optional<ImageFormat> image_format(const std::string& name);

/// Where gnuplot is, searched on PATH ("" if not found).
std::string find_gnuplot();

struct RenderOutcome {
  bool rendered = false;
  std::string message;  ///< gnuplot's complaints, or why it did not run
};

/// Writes NAME.dat and NAME.gp into a folder and runs gnuplot there, so the script keeps
/// working when a user edits and re-runs it by hand (`gnuplot NAME.gp`).
class FigureWriter {
 public:
  /// `gnuplot`: path of the executable, "" to write data and scripts only.
  FigureWriter(std::string folder, ImageFormat format, std::string gnuplot);

  /// Writes the data file and the script (throws ResultsError if it cannot), then renders.
  RenderOutcome write(const Figure& figure) const;
  std::string image_file(const Figure& figure) const;
  std::string script_text(const Figure& figure) const;
  const std::string& folder() const { return folder_; }

 private:
  std::string folder_;
  ImageFormat format_;
  std::string gnuplot_;
};

}  // namespace sweep::results
