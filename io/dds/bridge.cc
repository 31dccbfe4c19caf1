#include "io/dds/bridge.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <set>
#include <unordered_map>

#include "cfswarm_msgs.h"
#include "crazyflie_interfaces.h"
#include "engine/rotation.h"
#include "geometry_msgs.h"
#include "io/dds/participant.h"
#include "io/input_error.h"
#include "nav_msgs.h"
#include "rosgraph_msgs.h"
#include "sensor_msgs.h"

namespace cfswarm::dds {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kStateDepth = 10;     // ROS's default subscription depth
constexpr int kCommandDepth = 16;   // commands kept per reader between two tick boundaries
constexpr int kAutoMaxDrones = 50;  // "drones: auto" serves per-drone topics up to this many

// The command topics, per drone, and the swarm-wide one.
enum class CommandTopic : std::uint8_t {
  kPosition,
  kFullState,
  kVelocityWorld,
  kMotorSpeeds,
  kTakeoff,
  kLand,
  kGoTo,
  kStop,
  kCmdVel,
  kSwarm,
  kDiscovery,  // DDS's built-in publication topic: remote writers, for diagnostics
  // crazyswarm2's services over ROS 2's request/reply topics, per drone and for all/.
  kSrvTakeoff,
  kSrvLand,
  kSrvGoTo,
  kSrvNotifySetpointsStop,
};

struct ServiceType {
  const char* name;
  const dds_topic_descriptor_t* request;
  const dds_topic_descriptor_t* reply;
};
// In CommandTopic order from kSrvTakeoff.
const ServiceType kServices[] = {
    {"takeoff", &crazyflie_interfaces_srv_dds__Takeoff_Request__desc,
     &crazyflie_interfaces_srv_dds__Takeoff_Response__desc},
    {"land", &crazyflie_interfaces_srv_dds__Land_Request__desc,
     &crazyflie_interfaces_srv_dds__Land_Response__desc},
    {"go_to", &crazyflie_interfaces_srv_dds__GoTo_Request__desc,
     &crazyflie_interfaces_srv_dds__GoTo_Response__desc},
    {"notify_setpoints_stop", &crazyflie_interfaces_srv_dds__NotifySetpointsStop_Request__desc,
     &crazyflie_interfaces_srv_dds__NotifySetpointsStop_Response__desc},
};
constexpr const char* kAllNamespace = "all";

struct TopicType {
  const char* suffix;
  const dds_topic_descriptor_t* type;
};

// Per-drone command topics, in CommandTopic order.
const TopicType kCommandTopics[] = {
    {"cmd_position", &crazyflie_interfaces_msg_dds__Position__desc},
    {"cmd_full_state", &crazyflie_interfaces_msg_dds__FullState__desc},
    {"cmd_velocity_world", &crazyflie_interfaces_msg_dds__VelocityWorld__desc},
    {"cmd_motor_speeds", &cfswarm_msgs_msg_dds__MotorSpeeds__desc},
    {"takeoff", &cfswarm_msgs_msg_dds__Takeoff__desc},
    {"land", &cfswarm_msgs_msg_dds__Land__desc},
    {"go_to", &cfswarm_msgs_msg_dds__GoTo__desc},
    {"stop", &cfswarm_msgs_msg_dds__Stop__desc},
    {"cmd_vel", &geometry_msgs_msg_dds__Twist__desc},
};
const TopicType kStateTopics[] = {
    {"pose", &geometry_msgs_msg_dds__PoseStamped__desc},
    {"odom", &nav_msgs_msg_dds__Odometry__desc},
    {"imu", &sensor_msgs_msg_dds__Imu__desc},
    {"status", &cfswarm_msgs_msg_dds__Status__desc},
};
constexpr const char* kSwarmStateTopic = "rt/swarm/state";
constexpr const char* kSwarmCommandTopic = "rt/swarm/cmd";
constexpr const char* kClockTopic = "rt/clock";

std::string TopicName(const std::string& id, const char* suffix) {
  return "rt/" + id + "/" + suffix;
}

Eigen::Vector3d Vec(const geometry_msgs_msg_dds__Point_& p) { return {p.x, p.y, p.z}; }
Eigen::Vector3d Vec(const geometry_msgs_msg_dds__Vector3_& v) { return {v.x, v.y, v.z}; }

// Decoders from the wire types to DroneCommand (SI units; crazyswarm2's degrees converted).
DroneCommand Decode(const crazyflie_interfaces_msg_dds__Position_& m) {
  DroneCommand c;
  c.kind = DroneCommand::Kind::kPosition;
  c.stamp_ns = ToNs(m.header.stamp);
  c.p_W = {m.x, m.y, m.z};
  c.yaw_rad = static_cast<double>(m.yaw) * kPi / 180.0;
  return c;
}
DroneCommand Decode(const crazyflie_interfaces_msg_dds__FullState_& m) {
  DroneCommand c;
  c.kind = DroneCommand::Kind::kFullState;
  c.stamp_ns = ToNs(m.header.stamp);
  c.p_W = Vec(m.pose.position);
  const auto& q = m.pose.orientation;
  const double n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  c.yaw_rad = n2 > 0 ? EulerZyx(Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized()).z()
                     : (std::isfinite(n2) ? 0.0 : NAN);
  c.v_W = Vec(m.twist.linear);
  c.yaw_rate_radps = m.twist.angular.z;
  c.a_W = Vec(m.acc);
  return c;
}
DroneCommand Decode(const crazyflie_interfaces_msg_dds__VelocityWorld_& m) {
  DroneCommand c;
  c.kind = DroneCommand::Kind::kVelocity;
  c.stamp_ns = ToNs(m.header.stamp);
  c.v_W = Vec(m.vel);
  c.yaw_rate_radps = static_cast<double>(m.yaw_rate) * kPi / 180.0;
  return c;
}
DroneCommand Decode(const cfswarm_msgs_msg_dds__MotorSpeeds_& m) {
  DroneCommand c;
  c.kind = DroneCommand::Kind::kMotorSpeeds;
  c.stamp_ns = ToNs(m.header.stamp);
  for (int k = 0; k < 4; ++k) c.omega[k] = m.angular_velocities[k];
  return c;
}
DroneCommand Decode(const cfswarm_msgs_msg_dds__Takeoff_& m) {
  DroneCommand c;
  c.kind = DroneCommand::Kind::kTakeoff;
  c.stamp_ns = ToNs(m.header.stamp);
  c.p_W.z() = m.height;
  c.duration_s = ToSeconds(m.duration);
  return c;
}
DroneCommand Decode(const cfswarm_msgs_msg_dds__Land_& m) {
  DroneCommand c;
  c.kind = DroneCommand::Kind::kLand;
  c.stamp_ns = ToNs(m.header.stamp);
  c.p_W.z() = m.height;
  c.duration_s = ToSeconds(m.duration);
  return c;
}
DroneCommand Decode(const cfswarm_msgs_msg_dds__GoTo_& m) {
  DroneCommand c;
  c.kind = DroneCommand::Kind::kGoTo;
  c.stamp_ns = ToNs(m.header.stamp);
  c.relative = m.relative;
  c.p_W = Vec(m.goal);
  c.yaw_rad = m.yaw;
  c.duration_s = ToSeconds(m.duration);
  return c;
}
DroneCommand Decode(const cfswarm_msgs_msg_dds__Stop_& m) {
  DroneCommand c;
  c.kind = DroneCommand::Kind::kStop;
  c.stamp_ns = ToNs(m.header.stamp);
  return c;
}
// ROS's usual cmd_vel (geometry_msgs/Twist, as teleop tools send it): here the world velocity and
// the yaw rate (angular.z, rad/s). A Twist has no header: it acts now (kUnstamped, like a service
// request).
DroneCommand Decode(const geometry_msgs_msg_dds__Twist_& m) {
  DroneCommand c;
  c.kind = DroneCommand::Kind::kVelocity;
  c.stamp_ns = DroneCommand::kUnstamped;
  c.v_W = Vec(m.linear);
  c.yaw_rate_radps = m.angular.z;
  return c;
}

// Service requests carry no stamp: they act now (kUnstamped).
DroneCommand Decode(const crazyflie_interfaces_srv_dds__Takeoff_Request_& m) {
  DroneCommand c;
  c.kind = DroneCommand::Kind::kTakeoff;
  c.stamp_ns = DroneCommand::kUnstamped;
  c.p_W.z() = m.height;
  c.duration_s = ToSeconds(m.duration);
  return c;
}
DroneCommand Decode(const crazyflie_interfaces_srv_dds__Land_Request_& m) {
  DroneCommand c;
  c.kind = DroneCommand::Kind::kLand;
  c.stamp_ns = DroneCommand::kUnstamped;
  c.p_W.z() = m.height;
  c.duration_s = ToSeconds(m.duration);
  return c;
}
DroneCommand Decode(const crazyflie_interfaces_srv_dds__GoTo_Request_& m) {
  DroneCommand c;
  c.kind = DroneCommand::Kind::kGoTo;
  c.stamp_ns = DroneCommand::kUnstamped;
  c.relative = m.relative;
  c.p_W = Vec(m.goal);
  c.yaw_rad = m.yaw;
  c.duration_s = ToSeconds(m.duration);
  return c;
}
// notify_setpoints_stop: streaming ends, the high-level commander holds where the set-point is.
DroneCommand Decode(const crazyflie_interfaces_srv_dds__NotifySetpointsStop_Request_&) {
  DroneCommand c;
  c.kind = DroneCommand::Kind::kGoTo;
  c.stamp_ns = DroneCommand::kUnstamped;
  c.relative = true;
  return c;
}

DroneCommand Decode(const cfswarm_msgs_msg_dds__DroneCommand_& m) {
  DroneCommand c;
  c.kind = static_cast<DroneCommand::Kind>(m.kind);
  c.stamp_ns = ToNs(m.stamp);
  c.p_W = Vec(m.position);
  c.yaw_rad = m.yaw;
  c.v_W = Vec(m.velocity);
  c.a_W = Vec(m.acceleration);
  c.yaw_rate_radps = m.yaw_rate;
  c.duration_s = m.duration;
  c.relative = m.relative;
  for (int k = 0; k < 4; ++k) c.omega[k] = m.motor_speeds[k];
  return c;
}

}  // namespace

std::vector<TopicInfo> DroneTopics(const std::string& id) {
  std::vector<TopicInfo> out;
  for (const auto& t : kStateTopics) out.push_back({TopicName(id, t.suffix), t.type->m_typename});
  for (const auto& t : kCommandTopics)
    out.push_back({TopicName(id, t.suffix), t.type->m_typename, true});
  for (const auto& srv : kServices) {
    out.push_back({"rq/" + id + "/" + srv.name + "Request", srv.request->m_typename, true});
    out.push_back({"rr/" + id + "/" + srv.name + "Reply", srv.reply->m_typename});
  }
  return out;
}

std::vector<TopicInfo> SimulatorTopics() {
  std::vector<TopicInfo> out = {
      {kClockTopic, rosgraph_msgs_msg_dds__Clock__desc.m_typename},
      {kSwarmStateTopic, cfswarm_msgs_msg_dds__SwarmState__desc.m_typename},
      {kSwarmCommandTopic, cfswarm_msgs_msg_dds__SwarmCommand__desc.m_typename, true}};
  for (const auto& srv : kServices) {
    out.push_back({std::string("rq/") + kAllNamespace + "/" + srv.name + "Request",
                   srv.request->m_typename, true});
    out.push_back(
        {std::string("rr/") + kAllNamespace + "/" + srv.name + "Reply", srv.reply->m_typename});
  }
  return out;
}

std::uint32_t CommandCounters::rejected_total() const {
  std::uint32_t n = 0;
  for (std::uint32_t r : rejected) n += r;
  return n;
}

struct ReaderSlot {
  struct DdsBridge::Impl* impl = nullptr;
  dds_entity_t reader = 0;
  int vehicle = -1;  // -1: the swarm-wide topic
  CommandTopic topic = CommandTopic::kSwarm;
  dds_entity_t reply = 0;  // services: the reply writer
  std::atomic<bool> flag{false};
};

struct DdsBridge::Impl {
  Impl(Swarm& s, const DdsSpec& sp, bool q)
      : swarm(s), spec(sp), quiet(q), participant(ResolveDomain(sp.domain)) {}

  Swarm& swarm;
  DdsSpec spec;
  bool quiet;
  Tick state_div = 10, pose_div = 10, odom_div = 10, imu_div = 10, status_div = 100;
  Tick end_tick = 0;

  struct DroneIo {
    int vehicle = 0;
    dds_entity_t pose = 0, odom = 0, imu = 0, status = 0;
  };
  std::vector<DroneIo> drones;  // vehicles with per-drone topics
  dds_entity_t swarm_state_w = 0, clock_w = 0;
  std::deque<ReaderSlot> slots;  // stable addresses: the listeners point at them
  std::atomic<bool> pending{false};
  std::mutex mutex;
  std::condition_variable wake;

  std::unordered_map<std::string, int> index_of;
  std::vector<CommandCounters> counters;
  std::vector<Tick> last_command_tick;           // -1: none yet
  std::vector<std::int64_t> last_command_stamp;  // ns of simulated time; -1: none yet
  std::vector<std::uint8_t> logged;              // reasons already printed, bit per Rejection
  std::vector<std::uint8_t> timed_out;
  std::vector<double> resting_z;
  std::uint32_t unknown_ids = 0;
  std::set<std::string> unknown_logged;
  std::set<std::string> reported_writers;

  // Lockstep.
  std::vector<int> lockstep;           // members
  std::vector<std::int64_t> answered;  // the period each member answered last
  std::vector<std::uint8_t> late;      // timed out: not waited for until it answers again

  // The swarm-wide state sample, allocated once; its ids point at the vehicles' own (they never
  // change or move).
  std::vector<cfswarm_msgs_msg_dds__DroneState_> drone_states;
  std::string world_frame = "world";
  // Declared last, so deleted first: its readers' listeners point at `slots` and `wake`.
  Participant participant;

  std::int64_t StampNs(Tick tick) const {
    const int rate = swarm.clock().rate_hz;
    return static_cast<std::int64_t>(tick / rate) * 1000000000 +
           static_cast<std::int64_t>(tick % rate) * 1000000000 / rate;
  }
  double Seconds(std::int64_t ns) const { return 1e-9 * static_cast<double>(ns); }

  Tick Divisor(const char* what, double hz) const {
    const int rate = swarm.clock().rate_hz;
    const double ticks = rate / hz;
    if (!(hz > 0) || ticks < 1 || std::abs(ticks - std::round(ticks)) > 1e-9) {
      throw InputError(std::string("dds: ") + what + " " + FormatRate(hz) +
                       " Hz does not divide the physics rate of " + std::to_string(rate) + " Hz");
    }
    return static_cast<Tick>(std::llround(ticks));
  }
  static std::string FormatRate(double hz) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", hz);
    return buf;
  }

  void Setup();
  ReaderSlot& AddReader(int vehicle, CommandTopic topic, const std::string& name,
                        const dds_topic_descriptor_t* type);
  void AddServices(int vehicle, const std::string& ns);
  template <typename Request, typename Reply>
  void Serve(ReaderSlot& slot);
  void Drain();
  void TakeFrom(ReaderSlot& slot);
  void CheckWriter(const std::string& topic, const std::string& type);
  void Handle(int i, const DroneCommand& c);
  void Reject(int i, Rejection r, const DroneCommand& c, const std::string& why);
  void CheckTimeouts();
  void Publish(Tick tick, bool force_all);
  void PublishSwarm(Tick tick);
  void PublishDrone(const DroneIo& d, Tick tick, bool pose, bool odom, bool imu, bool status);
  void WaitPeriod(Tick tick);
};

namespace {

extern "C" void OnDataAvailable(dds_entity_t, void* arg) {
  auto* slot = static_cast<ReaderSlot*>(arg);
  slot->flag.store(true, std::memory_order_release);
  slot->impl->pending.store(true, std::memory_order_release);
  // Lockstep waits on this; taking the lock orders the flag before the waiter's check.
  { std::lock_guard<std::mutex> lock(slot->impl->mutex); }
  slot->impl->wake.notify_all();
}

}  // namespace

ReaderSlot& DdsBridge::Impl::AddReader(int vehicle, CommandTopic topic, const std::string& name,
                                       const dds_topic_descriptor_t* type) {
  ReaderSlot& slot = slots.emplace_back();
  slot.impl = this;
  slot.vehicle = vehicle;
  slot.topic = topic;
  dds_listener_t* listener = dds_create_listener(&slot);
  dds_lset_data_available(listener, OnDataAvailable);
  // Best effort: matches both best-effort and reliable writers (ROS's default is reliable).
  slot.reader = participant.Reader(participant.Topic(type, name), Reliability::kBestEffort,
                                   kCommandDepth, listener);
  dds_delete_listener(listener);
  return slot;
}

void DdsBridge::Impl::AddServices(int vehicle, const std::string& ns) {
  for (int k = 0; k < static_cast<int>(std::size(kServices)); ++k) {
    const ServiceType& srv = kServices[k];
    const std::string base = ns + "/" + srv.name;
    ReaderSlot& slot = AddReader(
        vehicle, static_cast<CommandTopic>(static_cast<int>(CommandTopic::kSrvTakeoff) + k),
        "rq/" + base + "Request", srv.request);
    slot.reply = participant.Writer(participant.Topic(srv.reply, "rr/" + base + "Reply"),
                                    Reliability::kReliable, kStateDepth);
  }
}

template <typename Request, typename Reply>
void DdsBridge::Impl::Serve(ReaderSlot& slot) {
  for (;;) {
    Taken taken(slot.reader);
    for (int k = 0; k < taken.size(); ++k) {
      if (!taken.valid(k)) continue;
      const Request& request = taken.get<Request>(k);
      const DroneCommand c = Decode(request);
      if (slot.vehicle >= 0) {
        Handle(slot.vehicle, c);
      } else {
        for (int i = 0; i < swarm.size(); ++i) Handle(i, c);
      }
      // The reply echoes the request header, so that the caller's rmw matches it.
      Reply reply{};
      reply.client_guid = request.client_guid;
      reply.sequence_number = request.sequence_number;
      Check(dds_write(slot.reply, &reply), "service reply");
    }
    if (taken.size() < Taken::kMax) return;
  }
}

void DdsBridge::Impl::Setup() {
  const int n = swarm.size();
  state_div = Divisor("rate", spec.rate_hz);
  pose_div = Divisor("pose_rate", spec.pose_rate_hz);
  odom_div = Divisor("odom_rate", spec.odom_rate_hz);
  imu_div = Divisor("imu_rate", spec.imu_rate_hz);
  status_div = Divisor("status_rate", spec.status_rate_hz);
  counters.resize(n);
  last_command_tick.assign(n, -1);
  last_command_stamp.assign(n, -1);
  logged.assign(n, 0);
  timed_out.assign(n, 0);
  answered.assign(n, -1);
  late.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    index_of.emplace(swarm.vehicle(i).id(), i);
    resting_z.push_back(swarm.vehicle(i).params().body_size_m.z() / 2);
  }

  // Which drones get per-drone topics.
  std::vector<int> served;
  if (spec.drones == "all" || (spec.drones == "auto" && n <= kAutoMaxDrones)) {
    for (int i = 0; i < n; ++i) served.push_back(i);
  } else if (spec.drones == "list") {
    for (const std::string& id : spec.drone_ids) {
      auto it = index_of.find(id);
      if (it == index_of.end()) throw InputError("dds.drones: unknown drone id '" + id + "'");
      served.push_back(it->second);
    }
  }
  for (int i : served) {
    DroneIo d;
    d.vehicle = i;
    const std::string& id = swarm.vehicle(i).id();
    auto writer = [&](int k) {
      return participant.Writer(
          participant.Topic(kStateTopics[k].type, TopicName(id, kStateTopics[k].suffix)),
          Reliability::kReliable, kStateDepth);
    };
    d.pose = writer(0);
    d.odom = writer(1);
    d.imu = writer(2);
    d.status = writer(3);
    drones.push_back(d);
    for (int k = 0; k < static_cast<int>(std::size(kCommandTopics)); ++k) {
      AddReader(i, static_cast<CommandTopic>(k), TopicName(id, kCommandTopics[k].suffix),
                kCommandTopics[k].type);
    }
    AddServices(i, id);
  }
  AddServices(-1, kAllNamespace);
  swarm_state_w = participant.Writer(
      participant.Topic(&cfswarm_msgs_msg_dds__SwarmState__desc, kSwarmStateTopic),
      Reliability::kReliable, 2);
  clock_w = participant.Writer(participant.Topic(&rosgraph_msgs_msg_dds__Clock__desc, kClockTopic),
                               Reliability::kReliable, 1);
  AddReader(-1, CommandTopic::kSwarm, kSwarmCommandTopic,
            &cfswarm_msgs_msg_dds__SwarmCommand__desc);
  {
    // Writers that can never reach a drone (an unknown id, a drone without per-drone topics, a
    // wrong type name, which DDS would silently not match) are reported once.
    ReaderSlot& slot = slots.emplace_back();
    slot.impl = this;
    slot.topic = CommandTopic::kDiscovery;
    dds_listener_t* listener = dds_create_listener(&slot);
    dds_lset_data_available(listener, OnDataAvailable);
    slot.reader = Check(dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION,
                                          nullptr, listener),
                        "cannot read DDS's publication topic");
    dds_delete_listener(listener);
  }

  drone_states.resize(n);
  for (int i = 0; i < n; ++i) {
    drone_states[i] = {};
    drone_states[i].id = const_cast<char*>(swarm.vehicle(i).id().c_str());
  }

  if (spec.lockstep) {
    if (spec.lockstep_drones.empty()) {
      for (int i = 0; i < n; ++i) {
        if (!swarm.vehicle(i).scripted()) lockstep.push_back(i);
      }
      if (lockstep.empty()) {
        throw InputError(
            "lockstep: every drone has scripted set-points, so none is controlled from outside "
            "(name them with --lockstep-drones)");
      }
    } else {
      for (const std::string& id : spec.lockstep_drones) {
        auto it = index_of.find(id);
        if (it == index_of.end()) throw InputError("lockstep: unknown drone id '" + id + "'");
        lockstep.push_back(it->second);
      }
    }
  }
}

void DdsBridge::Impl::Drain() {
  if (!pending.exchange(false, std::memory_order_acq_rel)) return;
  for (ReaderSlot& slot : slots) {
    if (slot.flag.exchange(false, std::memory_order_acq_rel)) TakeFrom(slot);
  }
}

void DdsBridge::Impl::CheckWriter(const std::string& topic, const std::string& type) {
  // rt/<id>/<command suffix>, or rt/swarm/cmd.
  const TopicType* expected = nullptr;
  std::string id;
  if (topic == kSwarmCommandTopic) {
    static const TopicType swarm_cmd{"", &cfswarm_msgs_msg_dds__SwarmCommand__desc};
    expected = &swarm_cmd;
  } else if (topic.rfind("rt/", 0) == 0) {
    const std::size_t slash = topic.find('/', 3);
    if (slash == std::string::npos) return;
    id = topic.substr(3, slash - 3);
    const std::string suffix = topic.substr(slash + 1);
    for (const auto& t : kCommandTopics) {
      if (suffix == t.suffix) expected = &t;
    }
  }
  if (expected == nullptr || !reported_writers.insert(topic + " " + type).second) return;
  if (!id.empty()) {
    auto it = index_of.find(id);
    if (it == index_of.end()) {
      std::fprintf(stderr,
                   "cfswarm: dds: a writer publishes on %s, but there is no drone '%s' in this "
                   "swarm: nothing will read it\n",
                   topic.c_str(), id.c_str());
      return;
    }
    bool served = false;
    for (const DroneIo& d : drones) served = served || d.vehicle == it->second;
    if (!served) {
      std::fprintf(stderr,
                   "cfswarm: dds: a writer publishes on %s, but drone '%s' has no per-drone topics "
                   "(dds.drones / --dds-drones); use %s\n",
                   topic.c_str(), id.c_str(), kSwarmCommandTopic);
      return;
    }
  }
  if (type != expected->type->m_typename) {
    std::fprintf(stderr,
                 "cfswarm: dds: a writer publishes %s on %s, but the simulator reads %s there: "
                 "DDS will not match them\n",
                 type.c_str(), topic.c_str(), expected->type->m_typename);
  }
}

void DdsBridge::Impl::TakeFrom(ReaderSlot& slot) {
  switch (slot.topic) {
    case CommandTopic::kSrvTakeoff:
      return Serve<crazyflie_interfaces_srv_dds__Takeoff_Request_,
                   crazyflie_interfaces_srv_dds__Takeoff_Response_>(slot);
    case CommandTopic::kSrvLand:
      return Serve<crazyflie_interfaces_srv_dds__Land_Request_,
                   crazyflie_interfaces_srv_dds__Land_Response_>(slot);
    case CommandTopic::kSrvGoTo:
      return Serve<crazyflie_interfaces_srv_dds__GoTo_Request_,
                   crazyflie_interfaces_srv_dds__GoTo_Response_>(slot);
    case CommandTopic::kSrvNotifySetpointsStop:
      return Serve<crazyflie_interfaces_srv_dds__NotifySetpointsStop_Request_,
                   crazyflie_interfaces_srv_dds__NotifySetpointsStop_Response_>(slot);
    default:
      break;
  }
  if (slot.topic == CommandTopic::kDiscovery) {
    for (;;) {
      Taken taken(slot.reader);
      for (int k = 0; k < taken.size(); ++k) {
        if (!taken.valid(k)) continue;
        const auto& e = taken.get<dds_builtintopic_endpoint_t>(k);
        CheckWriter(e.topic_name ? e.topic_name : "", e.type_name ? e.type_name : "");
      }
      if (taken.size() < Taken::kMax) return;
    }
  }
  // A reader may hold more than one batch: take until it is empty.
  for (;;) {
    Taken taken(slot.reader);
    if (taken.size() == 0) return;
    for (int k = 0; k < taken.size(); ++k) {
      if (!taken.valid(k)) continue;
      switch (slot.topic) {
        case CommandTopic::kPosition:
          Handle(slot.vehicle, Decode(taken.get<crazyflie_interfaces_msg_dds__Position_>(k)));
          break;
        case CommandTopic::kFullState:
          Handle(slot.vehicle, Decode(taken.get<crazyflie_interfaces_msg_dds__FullState_>(k)));
          break;
        case CommandTopic::kVelocityWorld:
          Handle(slot.vehicle, Decode(taken.get<crazyflie_interfaces_msg_dds__VelocityWorld_>(k)));
          break;
        case CommandTopic::kMotorSpeeds:
          Handle(slot.vehicle, Decode(taken.get<cfswarm_msgs_msg_dds__MotorSpeeds_>(k)));
          break;
        case CommandTopic::kTakeoff:
          Handle(slot.vehicle, Decode(taken.get<cfswarm_msgs_msg_dds__Takeoff_>(k)));
          break;
        case CommandTopic::kLand:
          Handle(slot.vehicle, Decode(taken.get<cfswarm_msgs_msg_dds__Land_>(k)));
          break;
        case CommandTopic::kGoTo:
          Handle(slot.vehicle, Decode(taken.get<cfswarm_msgs_msg_dds__GoTo_>(k)));
          break;
        case CommandTopic::kStop:
          Handle(slot.vehicle, Decode(taken.get<cfswarm_msgs_msg_dds__Stop_>(k)));
          break;
        case CommandTopic::kCmdVel:
          Handle(slot.vehicle, Decode(taken.get<geometry_msgs_msg_dds__Twist_>(k)));
          break;
        case CommandTopic::kDiscovery:
        case CommandTopic::kSrvTakeoff:
        case CommandTopic::kSrvLand:
        case CommandTopic::kSrvGoTo:
        case CommandTopic::kSrvNotifySetpointsStop:
          break;
        case CommandTopic::kSwarm: {
          const auto& m = taken.get<cfswarm_msgs_msg_dds__SwarmCommand_>(k);
          for (std::uint32_t e = 0; e < m.commands._length; ++e) {
            const auto& entry = m.commands._buffer[e];
            const std::string id = entry.id ? entry.id : "";
            auto it = index_of.find(id);
            if (it == index_of.end()) {
              ++unknown_ids;
              if (unknown_logged.insert(id).second) {
                std::fprintf(stderr,
                             "cfswarm: dds: %s: a command for '%s', which is no drone of this "
                             "swarm: ignored (counted in rt/swarm/state)\n",
                             kSwarmCommandTopic, id.c_str());
              }
              continue;
            }
            if (entry.kind < 1 || entry.kind > 8) {
              DroneCommand c = Decode(entry);
              c.kind = DroneCommand::Kind::kPosition;
              Reject(it->second, Rejection::kUnsupported, c,
                     "unknown command kind " + std::to_string(entry.kind));
              continue;
            }
            Handle(it->second, Decode(entry));
          }
          break;
        }
      }
    }
    if (taken.size() < Taken::kMax) return;
  }
}

void DdsBridge::Impl::Reject(int i, Rejection r, const DroneCommand& c, const std::string& why) {
  CommandCounters& n = counters[i];
  ++n.rejected[static_cast<int>(r)];
  n.last_rejection = std::string(ToString(r)) + ": " + why;
  const std::uint8_t bit = static_cast<std::uint8_t>(1u << static_cast<int>(r));
  if (!(logged[i] & bit)) {
    logged[i] |= bit;
    std::fprintf(stderr,
                 "cfswarm: dds: %s: rejected a %s command (%s): %s; not flown (further ones are "
                 "counted in rt/%s/status)\n",
                 swarm.vehicle(i).id().c_str(), ToString(c.kind), ToString(r), why.c_str(),
                 swarm.vehicle(i).id().c_str());
  }
}

void DdsBridge::Impl::Handle(int i, const DroneCommand& c) {
  const Tick now = swarm.clock().tick;
  const std::int64_t now_ns = StampNs(now);
  const std::int64_t period_ns = StampNs(state_div);
  char buf[200];
  // The stamp: the simulated time the command answers.
  if (c.stamp_ns == DroneCommand::kUnstamped) {
    // A service request: acts now, answers no lockstep period.
  } else if (spec.lockstep) {
    if (c.stamp_ns != now_ns) {
      std::snprintf(buf, sizeof buf, "stamped t = %.4f s, but the lockstep period is t = %.4f s",
                    Seconds(c.stamp_ns), Seconds(now_ns));
      return Reject(i, Rejection::kStale, c, buf);
    }
  } else if (c.stamp_ns != 0) {
    if (c.stamp_ns < last_command_stamp[i]) {
      std::snprintf(buf, sizeof buf, "stamped t = %.4f s, older than the last command (%.4f s)",
                    Seconds(c.stamp_ns), Seconds(last_command_stamp[i]));
      return Reject(i, Rejection::kStale, c, buf);
    }
    if (Seconds(now_ns - c.stamp_ns) > spec.max_command_age_s) {
      std::snprintf(buf, sizeof buf,
                    "stamped t = %.4f s, %.3f s behind the simulation (max_command_age %.3g s)",
                    Seconds(c.stamp_ns), Seconds(now_ns - c.stamp_ns), spec.max_command_age_s);
      return Reject(i, Rejection::kStale, c, buf);
    }
    if (c.stamp_ns > now_ns + period_ns) {
      std::snprintf(buf, sizeof buf, "stamped t = %.4f s, in the future (now t = %.4f s)",
                    Seconds(c.stamp_ns), Seconds(now_ns));
      return Reject(i, Rejection::kStale, c, buf);
    }
  }
  const Vehicle& v = swarm.vehicle(i);
  CommandLimits limits;
  const WorldSpec& world = swarm.config().world;
  if (world.has_bounds) {
    limits.bounds_min_W = world.bounds_min_W;
    limits.bounds_max_W = world.bounds_max_W;
  }
  if (world.physics.ground) limits.bounds_min_W.z() = std::max(limits.bounds_min_W.z(), 0.0);
  limits.max_speed_mps = spec.max_speed_mps;
  limits.max_rotor_speed_radps = v.params().max_rotor_speed_radps;
  std::string why;
  if (const Rejection r = CheckCommand(c, limits, &why); r != Rejection::kNone) {
    return Reject(i, r, c, why);
  }
  bool ok = true;
  Setpoint sp;
  ScheduledAction action;
  if (c.kind == DroneCommand::Kind::kMotorSpeeds) {
    swarm.SetExternalMotorSpeeds(i, c.omega);
  } else if (ToSetpoint(c, &sp)) {
    ok = swarm.SetExternalSetpoint(i, sp);
    if (!ok)
      why = std::string(ToString(v.controller_kind())) + " does not take " + ToString(sp.kind) +
            " set-points";
  } else if (ToAction(c, resting_z[i], &action)) {
    ok = swarm.CommandAction(i, action);
    if (!ok)
      why = std::string(ToString(v.controller_kind())) + " does not take the " +
            ToString(action.produces()) + " set-points of " + ToString(c.kind);
  }
  if (!ok) return Reject(i, Rejection::kUnsupported, c, why);
  ++counters[i].accepted;
  last_command_tick[i] = now;
  last_command_stamp[i] = c.stamp_ns > 0 ? c.stamp_ns : now_ns;
  timed_out[i] = 0;
  if (spec.lockstep && c.stamp_ns == now_ns) {
    answered[i] = now_ns;
    late[i] = 0;
  }
}

void DdsBridge::Impl::CheckTimeouts() {
  if (spec.command_timeout_s <= 0) return;
  const Tick now = swarm.clock().tick;
  const Tick limit =
      static_cast<Tick>(std::llround(spec.command_timeout_s * swarm.clock().rate_hz));
  for (int i = 0; i < swarm.size(); ++i) {
    if (last_command_tick[i] < 0 || timed_out[i] || now - last_command_tick[i] <= limit) continue;
    timed_out[i] = 1;
    const Vehicle& v = swarm.vehicle(i);
    bool landing = false;
    if (spec.land_on_timeout && v.armed()) {
      ScheduledAction land;
      land.kind = ScheduledAction::Kind::kLand;
      land.p_W.z() = resting_z[i];
      landing = swarm.CommandAction(i, land);
    }
    if (!quiet) {
      std::fprintf(stderr, "cfswarm: dds: %s: no command for %.2f s at t = %.2f s: %s\n",
                   v.id().c_str(), spec.command_timeout_s, swarm.clock().seconds(),
                   landing ? "landing" : "holding the last set-point");
    }
  }
}

void DdsBridge::Impl::PublishSwarm(Tick tick) {
  const int n = swarm.size();
  for (int i = 0; i < n; ++i) {
    const BodyState& s = swarm.state(i);
    const Vehicle& v = swarm.vehicle(i);
    auto& d = drone_states[i];
    d.state = static_cast<std::uint8_t>(v.status());
    d.armed = v.armed();
    d.position = {s.p_W.x(), s.p_W.y(), s.p_W.z()};
    d.orientation = {s.q_WB.x(), s.q_WB.y(), s.q_WB.z(), s.q_WB.w()};
    d.velocity = {s.v_W.x(), s.v_W.y(), s.v_W.z()};
    d.angular_velocity = {s.w_B.x(), s.w_B.y(), s.w_B.z()};
    d.last_command_stamp = FromNs(std::max<std::int64_t>(0, last_command_stamp[i]));
    d.commands_rejected = counters[i].rejected_total();
  }
  cfswarm_msgs_msg_dds__SwarmState_ m{};
  m.header.stamp = FromNs(StampNs(tick));
  m.header.frame_id = world_frame.data();
  m.tick = static_cast<std::uint64_t>(tick);
  m.drones._length = m.drones._maximum = static_cast<std::uint32_t>(n);
  m.drones._buffer = drone_states.data();
  m.drones._release = false;
  m.unknown_id_commands = unknown_ids;
  Check(dds_write(swarm_state_w, &m), "rt/swarm/state");
  rosgraph_msgs_msg_dds__Clock_ clock{};
  clock.clock = m.header.stamp;
  Check(dds_write(clock_w, &clock), "rt/clock");
}

void DdsBridge::Impl::PublishDrone(const DroneIo& d, Tick tick, bool pose, bool odom, bool imu,
                                   bool status) {
  const BodyState& s = swarm.state(d.vehicle);
  const Vehicle& v = swarm.vehicle(d.vehicle);
  const auto stamp = FromNs(StampNs(tick));
  char* frame = world_frame.data();
  char* child = const_cast<char*>(v.id().c_str());
  const geometry_msgs_msg_dds__Pose_ body_pose{{s.p_W.x(), s.p_W.y(), s.p_W.z()},
                                               {s.q_WB.x(), s.q_WB.y(), s.q_WB.z(), s.q_WB.w()}};
  if (pose) {
    geometry_msgs_msg_dds__PoseStamped_ m{};
    m.header = {stamp, frame};
    m.pose = body_pose;
    Check(dds_write(d.pose, &m), "pose");
  }
  if (odom) {
    nav_msgs_msg_dds__Odometry_ m{};
    m.header = {stamp, frame};
    m.child_frame_id = child;
    m.pose.pose = body_pose;
    const Eigen::Vector3d v_B = s.q_WB.conjugate() * s.v_W;  // the twist is in the child frame
    m.twist.twist.linear = {v_B.x(), v_B.y(), v_B.z()};
    m.twist.twist.angular = {s.w_B.x(), s.w_B.y(), s.w_B.z()};
    Check(dds_write(d.odom, &m), "odom");
  }
  if (imu) {
    sensor_msgs_msg_dds__Imu_ m{};
    m.header = {stamp, child};
    const ImuSample& sample = v.imu_sample();
    if (v.has_estimator()) {
      const Eigen::Quaterniond& q = v.estimate().q_WB;
      m.orientation = {q.x(), q.y(), q.z(), q.w()};
    } else {
      m.orientation = {0, 0, 0, 1};
      m.orientation_covariance[0] = -1;  // ROS: no orientation estimate
    }
    m.angular_velocity = {sample.gyro_B.x(), sample.gyro_B.y(), sample.gyro_B.z()};
    m.linear_acceleration = {sample.accel_B.x(), sample.accel_B.y(), sample.accel_B.z()};
    // White-noise variance per sample: density^2 * sample rate.
    const ImuParams& p = v.params().imu;
    const double g2 = p.gyro.noise_density * p.gyro.noise_density * p.rate_hz;
    const double a2 = p.accel.noise_density * p.accel.noise_density * p.rate_hz;
    for (int k = 0; k < 3; ++k) {
      m.angular_velocity_covariance[4 * k] = g2;
      m.linear_acceleration_covariance[4 * k] = a2;
    }
    Check(dds_write(d.imu, &m), "imu");
  }
  if (status) {
    const int i = d.vehicle;
    const CommandCounters& n = counters[i];
    cfswarm_msgs_msg_dds__Status_ m{};
    m.header = {stamp, frame};
    m.id = child;
    m.armed = v.armed();
    m.flying = v.armed() && s.p_W.z() > resting_z[i] + 0.02;
    m.crashed = v.status() == VehicleStatus::kCrashed;
    m.state = const_cast<char*>(ToString(v.status()));
    m.controller = const_cast<char*>(ToString(v.controller_kind()));
    m.command_source = const_cast<char*>(
        v.has_external_motor_speeds()
            ? "motor_speeds"
            : (last_command_tick[i] >= 0 ? "external" : (v.scripted() ? "script" : "none")));
    m.last_command_age =
        last_command_tick[i] < 0
            ? -1.0
            : static_cast<double>(tick - last_command_tick[i]) / swarm.clock().rate_hz;
    m.commands_accepted = n.accepted;
    m.commands_rejected = n.rejected_total();
    m.rejected_non_finite = n.rejected[static_cast<int>(Rejection::kNonFinite)];
    m.rejected_out_of_bounds = n.rejected[static_cast<int>(Rejection::kOutOfBounds)];
    m.rejected_motor_range = n.rejected[static_cast<int>(Rejection::kMotorRange)];
    m.rejected_stale = n.rejected[static_cast<int>(Rejection::kStale)];
    m.rejected_unsupported = n.rejected[static_cast<int>(Rejection::kUnsupported)];
    m.last_rejection = const_cast<char*>(n.last_rejection.c_str());
    Check(dds_write(d.status, &m), "status");
  }
}

void DdsBridge::Impl::Publish(Tick tick, bool force_all) {
  if (force_all || tick % state_div == 0) PublishSwarm(tick);
  // The same topics are due for every drone: most ticks, none.
  const bool pose = tick % pose_div == 0, odom = tick % odom_div == 0, imu = tick % imu_div == 0,
             status = force_all || tick % status_div == 0;
  if (!(pose || odom || imu || status)) return;
  for (const DroneIo& d : drones) PublishDrone(d, tick, pose, odom, imu, status);
}

void DdsBridge::Impl::WaitPeriod(Tick tick) {
  using Clock = std::chrono::steady_clock;
  const std::int64_t now_ns = StampNs(tick);
  // The first period also waits for the external controllers to start and discover us.
  const double timeout_s =
      tick == 0 ? std::max(spec.lockstep_timeout_s, 30.0) : spec.lockstep_timeout_s;
  const Clock::time_point deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                        std::chrono::duration<double>(timeout_s));
  Clock::time_point republish = Clock::now() + std::chrono::milliseconds(100);
  for (;;) {
    Drain();
    bool all = true;
    for (int i : lockstep) all = all && (late[i] || answered[i] == now_ns);
    if (all) return;
    const auto now = Clock::now();
    if (now >= deadline) {
      std::string names;
      for (int i : lockstep) {
        if (late[i] || answered[i] == now_ns) continue;
        late[i] = 1;
        names += (names.empty() ? "" : ", ") + swarm.vehicle(i).id();
      }
      std::fprintf(stderr,
                   "cfswarm: dds: lockstep: no command for t = %.4f s from %s within %.3g s; "
                   "going on without them until they answer again (they hold their last "
                   "set-point)\n",
                   Seconds(now_ns), names.c_str(), timeout_s);
      return;
    }
    if (now >= republish) {
      // A state sample lost or sent before a controller matched: send this period's again.
      Publish(tick, true);
      republish = now + std::chrono::milliseconds(100);
    }
    std::unique_lock<std::mutex> lock(mutex);
    wake.wait_until(lock, std::min(deadline, republish),
                    [&] { return pending.load(std::memory_order_acquire); });
  }
}

DdsBridge::DdsBridge(Swarm& swarm, const DdsSpec& spec, bool quiet)
    : impl_(std::make_unique<Impl>(swarm, spec, quiet)) {
  impl_->Setup();
}

DdsBridge::~DdsBridge() = default;

void DdsBridge::Begin(Swarm& swarm, double duration_s) {
  Impl& m = *impl_;
  m.end_tick = swarm.clock().TickAt(duration_s);
  if (m.quiet) return;
  std::string served =
      m.drones.empty() ? "no drone" : std::to_string(m.drones.size()) + " drone(s)";
  if (!m.drones.empty())
    served += " (rt/" + m.swarm.vehicle(m.drones.front().vehicle).id() + "/pose, ...)";
  std::fprintf(stderr,
               "dds: domain %d: %s at %s Hz, per-drone topics for %s; commands on %s and "
               "rt/<id>/cmd_*%s\n",
               m.participant.domain(), kSwarmStateTopic, Impl::FormatRate(m.spec.rate_hz).c_str(),
               served.c_str(), kSwarmCommandTopic, m.spec.lockstep ? "" : "");
  if (m.spec.lockstep) {
    std::fprintf(stderr, "dds: lockstep: every %s s of simulated time waits for %zu drone(s)\n",
                 Impl::FormatRate(1.0 / m.spec.rate_hz).c_str(), m.lockstep.size());
  }
}

void DdsBridge::BetweenTicks(Swarm& swarm) {
  Impl& m = *impl_;
  const Tick tick = swarm.clock().tick;
  m.Drain();
  if (tick % m.state_div == 0) m.CheckTimeouts();  // a sweep over every drone: once per period
  m.Publish(tick, false);
  if (m.spec.lockstep && tick % m.state_div == 0 && tick < m.end_tick) m.WaitPeriod(tick);
}

void DdsBridge::End(const Swarm& swarm) {
  Impl& m = *impl_;
  if (m.quiet) return;
  std::uint32_t accepted = 0, rejected = 0;
  for (int i = 0; i < swarm.size(); ++i) {
    accepted += m.counters[i].accepted;
    rejected += m.counters[i].rejected_total();
  }
  std::fprintf(stderr, "dds: %u command(s) accepted, %u rejected, %u for unknown drones\n",
               accepted, rejected, m.unknown_ids);
}

const CommandCounters& DdsBridge::counters(int vehicle) const { return impl_->counters[vehicle]; }
std::uint32_t DdsBridge::unknown_id_commands() const { return impl_->unknown_ids; }

}  // namespace cfswarm::dds
