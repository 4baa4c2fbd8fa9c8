// libFuzzer target: the ROS adapter's joystick mapping (cdds/ros/joystick.hpp), a Joy
// message's axes and buttons as the user's command, as cdds_assist_node reads every Joy.
// An input: the mapping (int8 axis_linear, axis_angular, deadman_button; float64
// scale_linear, scale_angular, dead_zone), the speed limits (float64 v_max, omega_max), then
// messages until the input ends: a byte of axes n_a (up to 255) and of buttons n_b, n_a float32
// axes and n_b int32 buttons (raw bytes: NaN, infinities, values far outside [-1, 1]).
// Contract: a mapping is usable or says why in one line (JoyMapping::error); with a usable one
// and limits as a policy has them (finite, > 0), every message gives either a command with
// 0 <= v <= v_max and -omega_max <= omega <= omega_max (finite), or false and a reason of one
// line; an unheld dead-man button gives (0, 0).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "cdds/ros/joystick.hpp"
#include "fuzz_input.hpp"

namespace {

using cdds::fuzz::take;

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz: %s\n", what.c_str());
  std::abort();
}

bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == std::string::npos; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  int8_t idx[3];
  double d[5];
  take(data, size, idx, sizeof idx);
  take(data, size, d, sizeof d);
  cdds::ros::JoyMapping m;
  m.axis_linear = idx[0];
  m.axis_angular = idx[1];
  m.deadman_button = idx[2];
  m.scale_linear = d[0];
  m.scale_angular = d[1];
  m.dead_zone = d[2];
  const double v_max = d[3], omega_max = d[4];
  const std::string error = m.error();
  if (!error.empty()) {
    if (!one_line(error)) finding("JoyMapping::error is not one line: [" + error + "]");
    return 0;
  }
  if (!(std::isfinite(v_max) && v_max > 0 && std::isfinite(omega_max) && omega_max > 0))
    return 0;  // the node passes the policy's limits, which load_actor checked
  std::vector<float> axes;
  std::vector<int> buttons;
  for (int message = 0; message < 32 && size > 0; ++message) {
    uint8_t counts[2];
    take(data, size, counts, sizeof counts);
    axes.assign(counts[0], 0.0f);
    buttons.assign(counts[1], 0);
    take(data, size, axes.data(), axes.size() * sizeof(float));
    take(data, size, buttons.data(), buttons.size() * sizeof(int));
    cdds::ros::UserCommand out{-7, -7};
    std::string why;
    if (!cdds::ros::joy_command(m, axes, buttons, v_max, omega_max, &out, &why)) {
      if (!one_line(why)) finding("joy_command's reason is not one line: [" + why + "]");
      continue;
    }
    if (!(std::isfinite(out.v) && out.v >= 0 && out.v <= v_max))
      finding("v = " + std::to_string(out.v) + " outside [0, v_max]");
    if (!(std::isfinite(out.omega) && std::abs(out.omega) <= omega_max))
      finding("omega = " + std::to_string(out.omega) + " outside [-omega_max, omega_max]");
    if (m.deadman_button >= 0 && buttons[static_cast<size_t>(m.deadman_button)] == 0 &&
        (out.v != 0 || out.omega != 0))
      finding("a command without the dead-man button held");
  }
  return 0;
}
