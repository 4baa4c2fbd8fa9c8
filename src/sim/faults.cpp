#include "cdds/sim/faults.hpp"

#include <cmath>

namespace cdds::sim {

FaultSpec parse_faults(io::MapReader& r) {
  FaultSpec f;
  {
    io::MapReader l = r.map("lidar");
    LidarFaults& x = f.lidar;
    x.dropout = l.get_in<double>("dropout", x.dropout, 0.0, 1.0);
    x.burst_share = l.get_in<double>("burst_share", x.burst_share, 0.0, 0.999);
    x.burst_beams = l.get_in<int>("burst_beams", x.burst_beams, 1, 10000);
    x.incidence_max = l.get_in<double>("incidence_max", x.incidence_max, 0.0, M_PI / 2);
    x.glass_boxes = l.get_in<double>("glass_boxes", x.glass_boxes, 0.0, 1.0);
    x.glass_return = l.get_in<double>("glass_return", x.glass_return, 0.0, 1.5707);
    x.spurious = l.get_in<double>("spurious", x.spurious, 0.0, 1.0);
    x.latency = l.get_in<int>("latency", x.latency, 0, 100);
    x.scan_drop = l.get_in<double>("scan_drop", x.scan_drop, 0.0, 1.0);
    x.stamp_on_arrival = l.get_choice("stamp", "capture", {"capture", "arrival"}) == "arrival";
    l.finish();
  }
  {
    io::MapReader o = r.map("odometry");
    OdometryFaults& x = f.odometry;
    x.scale_v = o.get_in<double>("scale_v", x.scale_v, -0.9, 0.9);
    x.scale_omega = o.get_in<double>("scale_omega", x.scale_omega, -0.9, 0.9);
    x.bias_v = o.get_in<double>("bias_v", x.bias_v, -1.0, 1.0);
    x.bias_omega = o.get_in<double>("bias_omega", x.bias_omega, -1.0, 1.0);
    x.slip = o.get_in<double>("slip", x.slip, 0.0, 1.0);
    x.slip_error = o.get_in<double>("slip_error", x.slip_error, -1.0, 10.0);
    o.finish();
  }
  return f;
}

}  // namespace cdds::sim
