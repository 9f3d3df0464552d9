// Links both installed libraries: creates the default engine through the C ABI and a receiver.
#include <chrono>
#include <cstdio>

#include "usolver.h"
#include "usolver/receiver/receiver.hpp"

int main() {
  const usolver_api* api = usolver_get_api(USOLVER_ABI_VERSION);
  usolver_engine* engine = nullptr;
  if (!api || api->create(nullptr, "unreal", nullptr, &engine) != USOLVER_OK) return 1;
  usolver_skeleton skeleton;
  api->get_skeleton(engine, &skeleton);
  usolver::Receiver receiver({"ipc:///tmp/usolver-consumer-test.ipc"});
  const bool quiet = receiver.poll(std::chrono::milliseconds(10)) == usolver::ReceiverEvent::none;  // nobody publishes
  std::printf("consumer: %u joints (%s), receiver %s\n", skeleton.joint_count, skeleton.length_unit, quiet ? "ok" : "?");
  api->destroy(engine);
  return quiet ? 0 : 1;
}
