// Losses that misbehave on purpose, for the plugin-boundary tests: `throwing_loss` throws on its n-th cost call,
// `nan_loss` returns NaN on it. Before that call both score as the trivial loss, so a registration gets going and
// the failure lands inside the parallel scoring of a population, where an escaping exception would end the process.
#include <atomic>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "c3reg/plugin.h"
#include "test_loss_component.h"

namespace {

enum class Fault { Throw, NaN };

class FaultyLoss : public c3reg_test::TrivialLoss {
 public:
  FaultyLoss(Fault fault, long fail_on_call) : fault_(fault), fail_on_call_(fail_on_call) {}
  double cost(const c3reg::KeyframeFeatures& a, const c3reg::KeyframeFeatures& b) const override {
    if (++calls_ == fail_on_call_) {
      if (fault_ == Fault::Throw)
        throw std::runtime_error("deliberate failure on call " + std::to_string(fail_on_call_));
      return std::numeric_limits<double>::quiet_NaN();
    }
    return TrivialLoss::cost(a, b);
  }

 private:
  Fault fault_;
  long fail_on_call_;
  mutable std::atomic<long> calls_{0};
};

void register_faulty(c3reg::Registry& r, const char* name, Fault fault) {
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::Loss;
  info.name = name;
  info.doc = "test loss that fails on its n-th cost call";
  info.params = {c3reg::ParamSpec::Int("fail_on_call", 20, 1, 1000000000, "the cost call that fails (1 = the first)")};
  info.create = [fault](const c3reg::Params& p) -> std::unique_ptr<c3reg::Component> {
    return std::make_unique<FaultyLoss>(fault, p.get_int("fail_on_call"));
  };
  r.add(std::move(info));
}

void register_all(c3reg::Registry& r) {
  register_faulty(r, "throwing_loss", Fault::Throw);
  register_faulty(r, "nan_loss", Fault::NaN);
}

}  // namespace
C3REG_DEFINE_PLUGIN(C3REG_TEST_PLUGIN_NAME, register_all)
