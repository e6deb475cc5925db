#include "sweep_view_codec.hpp"

namespace quadlab::server {

using nlohmann::json;

namespace {

json axes_to_json(const std::vector<GridAxis>& axes) {
  json out = json::array();
  for (const GridAxis& a : axes) out.push_back({{"path", a.path}, {"values", a.values}});
  return out;
}

}  // namespace

std::shared_ptr<const SweepLabels> sweep_labels(const SweepRequest& request) {
  return std::make_shared<const SweepLabels>(SweepLabels{request.axes, request.sweep.cells.size()});
}

json labelled_cell(const SweepLabels& labels, const CellAggregate& cell) {
  json out = cell_aggregate_to_json(cell);
  const auto c = static_cast<std::size_t>(cell.cell);
  out["values"] = c < labels.cells ? cell_values(labels.axes, cell.cell) : json::object();
  return out;
}

json labelled_aggregates(const SweepLabels& labels, const std::vector<CellAggregate>& cells) {
  json list = json::array();
  long long runs = 0;
  for (const CellAggregate& c : cells) {
    list.push_back(labelled_cell(labels, c));
    runs += c.runs;
  }
  return {{"runs", runs}, {"cells", std::move(list)}};
}

json sweep_progress_to_json(const SweepSnapshot& s) {
  return {{"done", s.done}, {"total", s.total}, {"elapsed_s", s.elapsed_s}, {"eta_s", s.eta_s},
          {"state", name_of(s.state)}};
}

json sweep_view_to_json(const SweepJob& job, const SweepSnapshot& s) {
  json view = sweep_progress_to_json(s);
  view["id"] = job.id();
  view["axes"] = axes_to_json(job.labels().axes);
  view["aggregates"] = labelled_aggregates(job.labels(), s.cells);
  if (s.state == SweepState::failed) view["error"] = s.error;
  return view;
}

}  // namespace quadlab::server
