// `aquasim virtual-axis --image ELF`: the same axis with the firmware on
// the QEMU Cortex-M4F image and the plant on the host (plant_sim/pil).
//
// The image has no ticks of its own: it runs in link mode, one supervised
// tick per kTick frame. The shell is the image's only master: each tick it
// sends the plant's sample and what the bench master asked since the last
// tick (control word, heard, setpoint), and applies the valve the image
// wrote to the plant. Every frame the bench master sends on the pty is
// relayed to the image as it is, between two ticks, and its one reply
// relayed back; control words, heartbeats and accepted setpoints (and a
// move-to's target) are also remembered for the next tick frames, since a
// tick frame carries the master's side. So to the bench master it is the
// QEMU board answering, with ticks it could never get from `--pil`.
#include <unistd.h>

#include <cstdio>

#include "aquaservo/hal/converters.h"
#include "aquaservo/plant_sim/pil_run.h"
#include "aquaservo/plant_sim/sensors.h"
#include "aquaservo/protocol/device_codec.h"
#include "aquaservo/protocol/device_messages.h"
#include "aquaservo/protocol/frame.h"
#include "aquaservo/protocol/message_codec.h"
#include "aquaservo/protocol/motion_codec.h"
#include "virtual_axis_options.h"

namespace aquaservo::aquasim {
namespace {

// The master's side of the next tick frame, from the frames relayed.
struct MasterSide {
  std::uint16_t control_word = supervisor::ControlWord::kRequestDisabled;
  bool heard = false;
  bool setpoint_new = false;
  float setpoint_m = 0.0f;

  // Notes what a relayed request asked, once the image accepted it.
  void take(const protocol::Frame& f, const protocol::Frame& reply) {
    namespace d = protocol::device;
    const auto t = static_cast<protocol::Type>(f.type);
    protocol::StatusReply st{};
    const bool ok = protocol::decode(reply, st) && st.status == protocol::Status::kOk;
    if (t == d::kControl) {
      protocol::Control c{};
      if (protocol::decode(f, c)) control_word = c.word;
      heard = true;
    } else if (t == d::kHeartbeat) {
      heard = true;
    } else if (t == protocol::Type::kSetpoint && ok) {
      protocol::Setpoint s{};
      if (protocol::decode(f, s)) setpoint_m = s.setpoint_m;
      heard = setpoint_new = true;
    } else if (t == protocol::kMoveToType && ok) {
      protocol::MoveTo m{};
      if (protocol::decode(f, m)) setpoint_m = m.target_m;
      heard = setpoint_new = true;
    }
  }
};

}  // namespace

std::int64_t run_image_axis(const std::string& elf, plant_sim::PlantModel& plant,
                            plant_sim::FaultInjector& faults, const plant_sim::ConverterOptions& conv,
                            int pty_fd, const Pacer& pacer, Lateness& late, ControlFile& control,
                            std::int64_t end_tick, std::string& err) {
  plant_sim::PilTarget target;
  plant_sim::PilLink link;
  link.kind = plant_sim::PilLink::Kind::kQemu;
  link.path = elf;
  if (!target.open(link, false, err)) return 0;
  plant_sim::PilSession& s = target.session();
  if (!s.link_mode()) {
    err = target.annotate(s.error());
    return 0;
  }
  const hal::DacScale dac = target.hello().dac;
  plant_sim::SensorModel sensors(conv, target.hello().adc);
  protocol::FrameParser from_master;
  MasterSide master;
  std::int64_t tick = 0;
  std::uint8_t buf[256];
  while (!stop_requested() && (end_tick == 0 || tick < end_tick)) {
    for (ssize_t n; (n = ::read(pty_fd, buf, sizeof buf)) > 0;) {
      for (ssize_t i = 0; i < n; ++i) {
        if (from_master.push(buf[i]) != protocol::ParseResult::kFrame) continue;
        const protocol::Frame f = from_master.frame();
        if (faults.link_silent()) continue;  // the cable is cut
        protocol::Frame reply{};
        if (!s.relay(f, reply, 10000)) {
          err = target.annotate(s.error());
          return tick;
        }
        master.take(f, reply);
        const protocol::Wire w = protocol::encode_frame(reply.type, reply.payload, reply.length, reply.version);
        for (std::size_t done = 0; done < w.size;) {
          const ssize_t k = ::write(pty_fd, w.bytes + done, w.size - done);
          if (k <= 0) break;
          done += static_cast<std::size_t>(k);
        }
      }
    }
    if (pacer.paced() && !pacer.wait(tick, pty_fd)) continue;
    if (pacer.paced()) late.add(Pacer::now_ns() - pacer.due_ns(tick));
    faults.begin_tick(tick);
    const protocol::Tick t{static_cast<std::uint32_t>(tick), faults.sensor(sensors.sample(plant)),
                           master.control_word, master.heard, master.setpoint_new, master.setpoint_m};
    protocol::TickReply r{};
    if (!s.tick(t, r)) {
      err = target.annotate(s.error());
      return tick;
    }
    master.heard = master.setpoint_new = false;
    const double v = r.valve_enabled ? faults.valve_volts(hal::counts_to_volts(faults.dac_output(r.valve_code), dac)) : 0.0;
    if (faults.jammed()) plant.block();
    plant.advance(v);
    ++tick;
    if (tick % 10 == 0)
      for (const std::string& note : control.poll(tick, faults)) std::fprintf(stderr, "%s\n", note.c_str());
  }
  return tick;
}

}  // namespace aquaservo::aquasim
