// The Batch panel's service. This build has no plan runner (core/batch): every action says
// so on the panel and in the log instead of pretending to run a plan.
#include "ramanbench/core/bench/batch_service.hpp"

namespace ramanbench::core::bench {
namespace {

class NoBatchRunner final : public BatchService {
 public:
  explicit NoBatchRunner(StatusBoard& board) : board_(board) {}
  void load(const std::string& plan_path) override {
    board_.update([&](StatusSnapshot& st) {
      st.batch = {};
      st.batch.plan_path = plan_path;
    });
  }
  void validate() override { refuse("validate"); }
  void run() override { refuse("run"); }
  void cancel() override {}

 private:
  void refuse(const char* what) {
    board_.update([&](StatusSnapshot& st) {
      st.batch.validated = true;
      st.batch.valid = false;
      st.batch.validation_message = "no plan runner in this build";
      st.batch.error = std::string("batch ") + what + ": no plan runner in this build";
      board_.append_log(st, LogLevel::warning, st.batch.error);
    });
  }
  StatusBoard& board_;
};

}  // namespace

std::unique_ptr<BatchService> make_batch_service(StatusBoard& board) { return std::make_unique<NoBatchRunner>(board); }

}  // namespace ramanbench::core::bench
