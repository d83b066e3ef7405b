// The campaign's unit-file reader (bench::ParseUnitRecord: JSON text -> a record that passes
// the schema), then what the report does with an accepted record: Table II's summary and
// markdown of a one-unit campaign.
#include "fuzz_target.h"
#include "wbmo/bench/report.h"
#include "wbmo/bench/store.h"

WBMO_FUZZ_TARGET(unit_file) {
  return wbmo::fuzz::AcceptOrReject([&] {
    const nlohmann::json record =
        wbmo::bench::ParseUnitRecord(wbmo::fuzz::AsText(data, size), "unit.json", nullptr);
    wbmo::bench::CampaignSpec spec;
    wbmo::bench::AlgorithmSpec a;
    a.name = record["algorithm"].get<std::string>();
    a.label = record["label"].get<std::string>();
    a.budget = static_cast<int>(std::min<long long>(record["budget"].get<long long>(), 1 << 20));
    a.first_seed = record["seed"].get<std::uint64_t>();
    spec.algorithms = {a};
    const std::vector<std::string> sets = {record["set"].get<std::string>()};
    const auto units = wbmo::bench::MakeUnits(spec, sets);
    const auto rows =
        wbmo::bench::Summarize(spec, sets, units, {wbmo::bench::WithoutHistory(record)});
    (void)wbmo::bench::TableMarkdown(spec, rows, {});
    (void)wbmo::bench::TableCsv(spec, rows);
  });
}
