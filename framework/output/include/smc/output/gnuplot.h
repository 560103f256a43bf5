#pragma once
/// @file gnuplot.h
/// Driving gnuplot safely: every piece of text enters a script as data, and gnuplot runs
/// without a shell.

#include <chrono>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace smc::output {

/// A gnuplot double-quoted string literal whose value is `text`, for labels and titles.
/// Only letters, digits, space and `,.:;_+-=/()[]%<>|*` appear in the literal; every other byte
/// (quotes, backslash, `@`, `$`, backquote, `#`, newline, non-ASCII) is written as an octal
/// escape `\ooo`, which gnuplot turns back into that byte inside the string value. So no text
/// can end the string, start a command, expand a macro (`@x`) or run a shell command
/// (backquotes, `system`). Control characters are shown as spaces, and text longer than
/// `max_bytes` is cut at a character boundary and ends with "...".
std::string gnuplot_string(std::string_view text, std::size_t max_bytes = 200);

/// The characters of a title line in a figure `pixels` wide at `font_pt`: 88 at 640 px and
/// 9 pt (Sans averages 6.7 px a character there: a margin of about 20 px either side); at
/// least 20.
std::size_t title_width(std::size_t pixels, double font_pt);

/// A figure's title as one gnuplot string literal (escaped as gnuplot_string() does) of at
/// most `max_lines` lines of at most `width` bytes each, lines joined by "\n" inside it. Each
/// of `parts` starts a line of its own (the first is the study's title, the last says what the
/// figure shows) and is broken at spaces, within a word only when the word is longer than a
/// line. What does not fit is cut at a character boundary and ends with "...": every part after
/// the first keeps at least its first line. Empty parts are left out. With a `joiner`, parts
/// that fit on one line together are that line, joined by it.
/// Linear in the size of `parts`; the literal is at most 4 · width · max_lines + 2 bytes
/// (plus 2 per line break) whatever their size.
std::string gnuplot_title(const std::vector<std::string_view>& parts, std::size_t width,
                          std::size_t max_lines = 4, std::string_view joiner = {});

/// Script lines that title a single-panel figure `pixels` wide at `font_pt` with
/// gnuplot_title() of `parts`, centred on the whole canvas (not on the plot, which long tic
/// labels push right), with a top margin that holds every line.
std::string gnuplot_canvas_title(const std::vector<std::string_view>& parts, std::size_t pixels,
                                 double font_pt, std::size_t max_lines = 4);

/// Full path of gnuplot on PATH, or empty.
std::filesystem::path find_gnuplot();

/// One gnuplot job: a script file run in a folder.
struct GnuplotJob {
  std::filesystem::path script;  ///< Relative to `dir` or absolute.
  std::string output;            ///< The file the script should create, relative to `dir`.
};

/// What became of one job.
struct GnuplotOutcome {
  bool ok = false;      ///< gnuplot exited 0 and the output file exists.
  std::string message;  ///< gnuplot's own words (its warnings when ok), or why it failed.
};

/// Runs `gnuplot <script>` for every job at once, each with `dir` as its working directory,
/// without a shell (fork and exec with an argument vector), with standard input closed and
/// its output captured. A job succeeds when gnuplot exits 0 and the output file exists. A job
/// still running after `timeout` is killed and fails.
std::vector<GnuplotOutcome> run_gnuplot(const std::filesystem::path& gnuplot,
                                        const std::filesystem::path& dir,
                                        const std::vector<GnuplotJob>& jobs,
                                        std::chrono::milliseconds timeout);

/// Figures of a study, ready to draw: their (output file, gnuplot script), the data files the
/// scripts read (relative to the folder they are drawn in) and notes on figures left out.
struct FigureSet {
  std::vector<std::pair<std::string, std::string>> scripts;
  std::vector<std::string> data;
  std::vector<std::string> notes;
};

/// Draws figures of a study in `dir`: each (output file, gnuplot script) is written as a hidden
/// script beside its output, run (all at once, 60 s each) and removed. Figures are secondary:
/// nothing is thrown for one that is not drawn.
/// @returns a note per figure not drawn, with gnuplot's reason, or one note when gnuplot is
///          not on PATH.
std::vector<std::string> draw_figures(
    const std::filesystem::path& dir,
    const std::vector<std::pair<std::string, std::string>>& figures);

}  // namespace smc::output
