#include "twin/core/trajectory_csv.h"

#include <algorithm>
#include <stdexcept>
#include <string_view>

#include "twin/core/atomic_file.h"
#include "twin/core/error.h"
#include "twin/core/internal/text_input.h"
#include "twin/core/joint_values.h"

namespace twin {
namespace {

using internal::quoteForMessage;

struct CsvLine {
  long number = 0;        // 1-based line in the file
  std::string_view text;  // comment removed, blanks trimmed, non-empty
};

// Content lines of the file with their numbers: '\n', "\r\n" or '\r'-only endings (spreadsheets
// on old Macs write those), '#' comments removed, a UTF-8 byte order mark (spreadsheets' "CSV UTF-8")
// skipped.
std::vector<CsvLine> contentLines(const std::string& text, long& line_count) {
  std::vector<CsvLine> lines;
  std::string_view rest(text);
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);
  long& number = line_count;
  number = 0;
  while (!rest.empty()) {
    ++number;
    const std::size_t end = rest.find_first_of("\r\n");
    std::string_view line = rest.substr(0, end);
    const std::size_t ending = end == std::string_view::npos ? 0 : rest.substr(end, 2) == "\r\n" ? 2 : 1;
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + ending);
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    line = internal::trimBlanks(line);
    if (!line.empty()) lines.push_back({number, line});
  }
  return lines;
}

std::vector<std::string_view> splitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  while (true) {
    const std::size_t comma = line.find(',');
    cells.push_back(internal::trimBlanks(line.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return cells;
}

struct Column {
  std::string name;    // as written in the header
  int q_index = -1;    // -1 for the time column
  bool degrees = false;
};

std::string jointList(const RobotModel& robot) {
  std::string s;
  for (const auto& n : robot.jointNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// Maps header cells to time and joints; every actuated joint exactly once.
std::vector<Column> parseHeader(const CsvLine& header, const std::string& file,
                                const RobotModel& robot) {
  const std::string where = lineRef(header.number);
  const auto cells = splitCells(header.text);
  if (cells.front() != "time" && cells.front() != "time_s") {
    std::string found = quoteForMessage(cells.front());
    if (cells.size() == 1 && header.text.find(';') != std::string_view::npos) {
      found += " (values must be separated by ',', not ';')";
    }
    throw InputError(file, where, "column 1", "'time' (seconds)", found);
  }
  std::vector<Column> columns{{std::string(cells.front()), -1, false}};
  std::vector<int> column_of_q(std::size_t(robot.dof()), -1);
  for (std::size_t c = 1; c < cells.size(); ++c) {
    const std::string name(cells[c]);
    const std::string field = "column " + std::to_string(c + 1);
    if (name.empty()) throw InputError(file, where, field, "a joint name", "an empty column name");
    int j = robot.jointIndex(name);
    bool degrees = false;
    constexpr std::string_view kDeg = "_deg";
    if (j < 0 && name.size() > kDeg.size() && name.ends_with(kDeg)) {
      j = robot.jointIndex(name.substr(0, name.size() - kDeg.size()));
      degrees = j >= 0;
    }
    if (j < 0 || !robot.joints[std::size_t(j)].actuated()) {
      throw InputError(file, where, field,
                       "an actuated joint of robot " + quoteForMessage(robot.name) + " (" + jointList(robot) +
                           "), optionally with the suffix _deg",
                       (j < 0 ? "the unknown joint " : "the non-actuated joint ") + quoteForMessage(name));
    }
    const Joint& joint = robot.joints[std::size_t(j)];
    if (degrees && !isAngular(joint)) {
      throw InputError(file, where, field, "_deg only on revolute or continuous joints",
                       quoteForMessage(name) + " on a prismatic joint (give metres, no suffix)");
    }
    int& seen = column_of_q[std::size_t(joint.q_index)];
    if (seen >= 0) {
      throw InputError(file, where, field,
                       "each joint once (" + joint.name + " is already column " +
                           std::to_string(seen + 1) + ")",
                       quoteForMessage(name));
    }
    seen = int(c);
    columns.push_back({name, joint.q_index, degrees});
  }
  std::string missing;
  for (int k = 0; k < robot.dof(); ++k) {
    if (column_of_q[std::size_t(k)] < 0) {
      missing += (missing.empty() ? "" : ", ") + robot.jointNames()[std::size_t(k)];
    }
  }
  if (!missing.empty()) {
    throw InputError(file, where, "header", "a column for every actuated joint",
                     "no column for " + missing);
  }
  return columns;
}

}  // namespace

Trajectory parseTrajectoryCsv(const std::string& text, const std::string& file,
                              const RobotModel& robot, const TrajectoryCheckOptions& options) {
  long line_count = 0;
  const auto lines = contentLines(text, line_count);
  if (lines.empty()) {
    throw InputError(file, lineRef(1), "header", "a header line: time, <joint names>",
                     "an empty file");
  }
  const auto columns = parseHeader(lines.front(), file, robot);
  Trajectory tr;
  tr.joint_names = robot.jointNames();
  std::vector<long> sample_lines;
  for (std::size_t li = 1; li < lines.size(); ++li) {
    const CsvLine& line = lines[li];
    const std::string where = lineRef(line.number);
    const auto cells = splitCells(line.text);
    if (cells.size() != columns.size()) {
      std::string found = std::to_string(cells.size());
      if (cells.size() > columns.size()) found += " (a decimal comma? numbers use '.')";
      throw InputError(file, where, "row",
                       std::to_string(columns.size()) + " comma-separated values like the header",
                       found);
    }
    double t = 0.0;
    Eigen::VectorXd q(robot.dof());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const auto value = internal::parseFiniteDouble(cells[c]);
      if (!value) {
        throw InputError(file, where, columns[c].name, "a finite number (decimal point '.')",
                         cells[c].empty() ? std::string("an empty value") : quoteForMessage(cells[c]));
      }
      if (columns[c].q_index < 0) {
        t = *value;
        continue;
      }
      const int k = columns[c].q_index;
      const Joint& joint = robot.joints[std::size_t(robot.actuated_joints[std::size_t(k)])];
      double v = columns[c].degrees ? *value * (M_PI / 180.0) : *value;
      // Rounding slack at the limits as for taught programs (joint_values.h); values farther out
      // stay as they are and validateTrajectory reports them.
      const double slack = displayToSi(joint, kDisplayLimitSlack);
      if (v < joint.limits.lower && v >= joint.limits.lower - slack) v = joint.limits.lower;
      if (v > joint.limits.upper && v <= joint.limits.upper + slack) v = joint.limits.upper;
      q[k] = v;
    }
    tr.times.push_back(t);
    tr.positions.push_back(std::move(q));
    sample_lines.push_back(line.number);
  }
  if (tr.times.empty()) {
    throw InputError(file, lineRef(line_count), "rows",
                     "at least one data row after the header", "none");
  }
  validateTrajectory(tr, robot, file,
                     [&](std::size_t i) { return lineRef(sample_lines[i]); }, options);
  return tr;
}

Trajectory readTrajectoryCsv(const std::filesystem::path& file, const RobotModel& robot,
                             const TrajectoryCheckOptions& options) {
  return parseTrajectoryCsv(internal::readTextFile(file), file.string(), robot, options);
}

std::string formatTrajectoryCsv(const Trajectory& tr, const RobotModel& robot,
                                const TrajectoryCsvWriteOptions& options) {
  if (tr.joint_names != robot.jointNames()) {
    throw std::invalid_argument("formatTrajectoryCsv: joint_names differ from the robot's");
  }
  std::vector<bool> degrees;
  std::string out = "time";
  for (int k = 0; k < robot.dof(); ++k) {
    const Joint& joint = robot.joints[std::size_t(robot.actuated_joints[std::size_t(k)])];
    degrees.push_back(options.angles_in_degrees && isAngular(joint));
    out += "," + joint.name + (degrees.back() ? "_deg" : "");
  }
  out += "\n";
  for (std::size_t i = 0; i < tr.times.size(); ++i) {
    out += internal::formatDouble(tr.times[i]);
    const Eigen::VectorXd& q = tr.positions.at(i);
    if (q.size() != robot.dof()) {
      throw std::invalid_argument("formatTrajectoryCsv: sample with the wrong joint count");
    }
    for (int k = 0; k < robot.dof(); ++k) {
      out += ",";
      out += internal::formatDouble(degrees[std::size_t(k)] ? q[k] * (180.0 / M_PI) : q[k]);
    }
    out += "\n";
  }
  return out;
}

void writeTrajectoryCsv(const std::filesystem::path& file, const Trajectory& trajectory,
                        const RobotModel& robot, const TrajectoryCsvWriteOptions& options) {
  const std::string text = formatTrajectoryCsv(trajectory, robot, options);
  writeFileAtomically(file, text);
}

}  // namespace twin
