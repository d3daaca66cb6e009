#include "foundation/law_host.hpp"

#include <stdexcept>

namespace trackdyn::foundation {

LawHost::LawHost(std::shared_ptr<const plugin::LawInstance> law, std::vector<double> lengths)
    : law_(std::move(law)), lengths_(std::move(lengths)) {
  state_size_ = law_->state_size();
  if (state_size_ < 0) throw plugin::PluginError("law '" + law_->law().name() + "': negative state size");
  const std::size_t n = lengths_.size();
  committed_.assign(n * static_cast<std::size_t>(state_size_), 0.0);
  trial_ = committed_;
  u_.assign(n, 0.0);
  v_.assign(n, 0.0);
  force_.assign(n, 0.0);
  dfdu_.assign(n, 0.0);
  dfdv_.assign(n, 0.0);
  reset();
}

void LawHost::reset() {
  if (state_size_ > 0) {
    law_->init_state(lengths_, committed_);
    trial_ = committed_;
  }
}

int32_t LawHost::evaluate(double dt) {
  td_batch b{};
  b.count = static_cast<int64_t>(lengths_.size());
  b.state_size = state_size_;
  b.committed = committed_.data();
  b.trial = trial_.data();
  b.u = u_.data();
  b.v = v_.data();
  b.length = lengths_.data();
  b.dt = dt;
  b.force = force_.data();
  b.dfdu = dfdu_.data();
  b.dfdv = dfdv_.data();
  b.failed_index = -1;
  td_message m{};
  const int32_t status = law_->evaluate(b, m);
  if (status != TD_OK) [[unlikely]] {
    failed_index_ = b.failed_index;
    m.text[TD_MESSAGE_CAPACITY - 1] = '\0';
    message_ = m.text;
  }
  return status;
}

}  // namespace trackdyn::foundation
