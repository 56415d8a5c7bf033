// The plots: signals.csv read, the default plots chosen (or --signals), each
// decimated to at most kMaxPlotRate samples per second.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "fulcrum/engine/numbers.h"

#include "parts.h"

namespace fulcrum::view::detail {

namespace {
constexpr double kMaxPlotRate = 250.0;  // plot samples per second, at most
}

int Table::index(const std::string& n) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == n) return static_cast<int>(i);
  return -1;
}

// Numbers as the run wrote them (shortest round trip, "nan", "inf"),
// independent of the process locale.
Table readCsv(const std::string& path) {
  Table t;
  t.source = path;
  std::istringstream in(readText(path, "signals file"));
  std::string line;
  if (!std::getline(in, line)) inputError(path + ": empty signals file");
  {
    std::stringstream hs(line);
    for (std::string n; std::getline(hs, n, ',');) t.names.push_back(n);
  }
  t.cols.resize(t.names.size());
  long row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    std::stringstream rs(line);
    std::size_t c = 0;
    for (std::string cell; std::getline(rs, cell, ','); ++c) {
      if (c >= t.names.size()) inputError(path + ": line " + std::to_string(row) + ": more cells than columns");
      double x = 0.0;
      if (parseNumber(cell, x) != NumberStatus::Ok)
        inputError(path + ": line " + std::to_string(row) + ": column '" + t.names[c] + "': not a number: '" + cell + "'");
      t.cols[c].push_back(x);
    }
    if (c != t.names.size())
      inputError(path + ": line " + std::to_string(row) + ": " + std::to_string(c) + " cells, expected " + std::to_string(t.names.size()));
  }
  if (t.index("t") != 0) inputError(path + ": the first column is not 't'");
  return t;
}

namespace {

PlotSpec namedPlot(const std::string& signals, const Table* csv, const io::LogReader& log) {
  PlotSpec p{"Signals", {}};
  std::stringstream ss(signals);
  for (std::string item; std::getline(ss, item, ',');) {
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    if (item.empty()) usageError("--signals: empty signal name in '" + signals + "'");
    if (csv && csv->index(item) < 0) {
      std::string columns;
      for (std::size_t c = 1; c < csv->names.size() && c < 40; ++c) columns += (c > 1 ? ", " : "") + csv->names[c];
      if (csv->names.size() > 40) columns += ", ...";
      inputError(csv->source + ": no signal '" + item + "' (the columns of signals.csv: " + columns + ")");
    }
    if (!csv && log.layout().index(item) < 0)
      inputError(log.path() + ": no signal '" + item + "' (list the log's with 'fulcrum log-csv " + log.path() + " --list')");
    p.series.push_back(item);
  }
  return p;
}

std::vector<PlotSpec> csvPlots(const Table& csv) {
  std::vector<PlotSpec> plots;
  auto prefixed = [&](const std::vector<std::string>& prefixes) {
    std::vector<std::string> out;
    for (const std::string& nm : csv.names)
      for (const std::string& pre : prefixes)
        if (nm.rfind(pre, 0) == 0) out.push_back(nm);
    return out;
  };
  PlotSpec torque{"Contact torque, desired vs measured [N m]", {}};
  for (const std::string& nm : csv.names)
    if (nm.rfind("tau_d_", 0) == 0) {
      torque.series.push_back(nm);
      const std::string meas = "tau_" + nm.substr(6);
      if (csv.index(meas) >= 0) torque.series.push_back(meas);
    }
  plots.push_back(torque);
  plots.push_back({"ZMP, sole frame [m]", prefixed({"zmp_x.", "zmp_y."})});
  plots.push_back({"CoG [m]", prefixed({"com_x", "com_y", "com_z"})});
  plots.push_back({"Angular momentum about the support point [kg m²/s]", prefixed({"L_x", "L_y", "L_z"})});
  return plots;
}

std::vector<PlotSpec> logPlots(const io::LogReader& log, const std::vector<sim::Sole>& soles) {
  PlotSpec torque{"F/T torque (log) [N m]", {}}, zp{"ZMP, world (log) [m]", {}};
  for (const auto& s : soles) {
    torque.series.push_back("ft." + s.spec.name + ".tx");
    torque.series.push_back("ft." + s.spec.name + ".ty");
    zp.series.push_back("zmp." + s.spec.name + ".wx");
    zp.series.push_back("zmp." + s.spec.name + ".wy");
  }
  std::vector<PlotSpec> plots = {torque, zp};
  if (log.layout().index("q.base.x") >= 0) plots.push_back({"Base position (log) [m]", {"q.base.x", "q.base.y", "q.base.z"}});
  return plots;
}

}  // namespace

std::vector<PlotSpec> choosePlots(const std::string& signals, const Table* csv, const io::LogReader& log,
                                  const std::vector<sim::Sole>& soles) {
  if (!signals.empty()) return {namedPlot(signals, csv, log)};
  std::vector<PlotSpec> plots = csv ? csvPlots(*csv) : logPlots(log, soles);
  plots.erase(std::remove_if(plots.begin(), plots.end(), [](const PlotSpec& p) { return p.series.empty(); }), plots.end());
  return plots;
}

json plotData(const std::vector<PlotSpec>& plots, const Table* csv, const io::LogReader& log) {
  const io::LogLayout& layout = log.layout();
  const int f_t = layout.index("t");
  const long n = log.numRecords();
  const double t_first = log.f64(0, f_t), t_last = log.f64(n - 1, f_t);
  json out = json::array();
  for (const PlotSpec& p : plots) {
    std::vector<float> t;
    std::vector<std::vector<float>> ys(p.series.size());
    if (csv) {
      const auto& tc = csv->cols[0];
      const double span = tc.size() > 1 ? tc.back() - tc.front() : 0.0;
      const std::size_t every = span > 0 ? std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(static_cast<double>(tc.size()) / (span * kMaxPlotRate)))) : 1;
      for (std::size_t r = 0; r < tc.size(); r += every) {
        t.push_back(static_cast<float>(tc[r]));
        for (std::size_t k = 0; k < p.series.size(); ++k)
          ys[k].push_back(static_cast<float>(csv->cols[static_cast<std::size_t>(csv->index(p.series[k]))][r]));
      }
    } else {
      const double span = t_last - t_first;
      const long every = span > 0 ? std::max<long>(1, static_cast<long>(std::ceil(static_cast<double>(n) / (span * kMaxPlotRate)))) : 1;
      std::vector<int> idx;
      for (const std::string& s : p.series) idx.push_back(layout.index(s));
      for (long r = 0; r < n; r += every) {
        t.push_back(static_cast<float>(log.f64(r, f_t)));
        for (std::size_t k = 0; k < idx.size(); ++k) {
          const io::LogField& fd = layout.fields()[static_cast<std::size_t>(idx[k])];
          const double x = fd.type == io::FieldType::F64 ? log.f64(r, idx[k]) : static_cast<double>(log.bits(r, idx[k]));
          ys[k].push_back(static_cast<float>(x));
        }
      }
    }
    json y = json::array();
    for (const auto& col : ys) y.push_back(b64(col));
    out.push_back({{"title", p.title}, {"series", p.series}, {"t", b64(t)}, {"y", y}});
  }
  return out;
}

}  // namespace fulcrum::view::detail
