// Fuzzes the trial-log reader (bench::read_trial_log): the trials.jsonl that resume, Table 2 and
// the failure analysis read back. A record that parses must also write and parse again to the
// same bytes (the log's round trip, which resume relies on).
#include "fuzz_input.h"
#include "vgrasp/bench/trial_log.h"

using namespace vgrasp;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fuzz::fs::path file = fuzz::folder("fuzz_trial_log") / "trials.jsonl";
  fuzz::write_bytes(file, data, size);
  std::vector<bench::TrialRecord> records;
  fuzz::expect_clean([&] { records = bench::read_trial_log(file.string()); });
  for (const auto& r : records) {
    const std::string once = bench::to_json_line(r);
    std::string twice;
    try {
      twice = bench::to_json_line(bench::trial_record_from_json(once, file.string(), 1));
    } catch (const Error& e) {
      std::fprintf(stderr, "fuzz: the reader refuses what the writer wrote: %s\n%s\n", e.what(),
                   once.c_str());
      std::abort();
    }
    if (once != twice) {
      std::fprintf(stderr, "fuzz: a record does not round-trip:\n%s\n%s\n", once.c_str(),
                   twice.c_str());
      std::abort();
    }
  }
  return 0;
}
