#include "herd/render/window.hpp"

namespace herd::render {

void ViewInputTracker::button(bool down, glm::dvec2 at) {
  dragging_ = down;
  last_ = at;
}

void ViewInputTracker::cursor(glm::dvec2 at) {
  if (dragging_) pending_.drag += glm::vec2(at - last_);
  last_ = at;
}

ViewInput ViewInputTracker::take() {
  const ViewInput taken = pending_;
  pending_ = ViewInput{};
  return taken;
}

}  // namespace herd::render
