// THE definition of every eBug message: each record's fields in wire order, each message's type id.
// Nothing else in the project describes a message layout; encoding, decoding, the schema hash,
// the JSON of ebug-frame and the byte tables of docs/protocol.md are all expanded from here.
//
//   F(codec, member)                  one field (codecs.h), little-endian
//   A(Record, count, items, capacity) a counted array: count (u8, or u16le above 255), then items
//
// Records named Core* describe the core's own types (ebug::core), field by field; the others are
// structs that messages.h declares from these lists. Changing anything here changes the schema
// hash, so firmware and base station built from different definitions refuse each other.
#ifndef EBUG_PROTOCOL_MESSAGE_DEFS_H
#define EBUG_PROTOCOL_MESSAGE_DEFS_H

// --- records of the core's own types --------------------------------------------------------------
#define EBUG_RECORD_CorePeerMessage(F, A) \
  F(PeerKindU8, kind)                     \
  F(RobotId, sender_id)                   \
  F(RobotIdOrNone, subject_id)            \
  F(U8, shape_index)                      \
  F(FpIndex, fp_index)                    \
  F(U16, round)                           \
  F(F32, value)

#define EBUG_RECORD_CorePeerMessageList(F, A) A(CorePeerMessage, count, items, core::kMaxPeerMessages)

#define EBUG_RECORD_CoreLeaderConstraint(F, A) \
  F(FpIndex, leader_fp)                        \
  F(DistanceFactorU16, distance_factor)        \
  F(AngleQ15, angle_rad)

#define EBUG_RECORD_CoreFpSpec(F, A) A(CoreLeaderConstraint, leader_count, leaders, core::kMaxLocalLeaders)

#define EBUG_RECORD_CoreShape(F, A) A(CoreFpSpec, fp_count, fps, core::kMaxFps)

// --- protocol records -------------------------------------------------------------------------------
// HELLO is also the signing handshake (docs/protocol.md, "Signed messages"): `echo` is the counter of
// the signed HELLO this one answers (0: none, it is a challenge and asks for an answer), and
// `counter_high` (last, right before the trailer's low 16 bits) holds the high 16 bits of a signed
// HELLO's counter, so a HELLO carries its whole counter (auth/ fills it when signing; 0 unsigned).
#define EBUG_RECORD_Hello(F, A) \
  F(U8, firmware_major)         \
  F(U8, firmware_minor)         \
  F(U8, firmware_patch)         \
  F(NodeRoleU8, role)           \
  F(U16, schema_hash)           \
  F(U8, max_robots)             \
  F(U8, max_objects)            \
  F(U32, echo)                  \
  F(U16, counter_high)

#define EBUG_RECORD_Ping(F, A) F(U32, token)

#define EBUG_RECORD_Pong(F, A) \
  F(U32, token)                \
  F(U32, responder_time_ms)

#define EBUG_RECORD_Stop(F, A) \
  F(StopReasonU8, reason)      \
  F(RobotIdOrNone, target_id)

#define EBUG_RECORD_Drive(F, A) \
  F(SpeedMmS, v_mm_s)           \
  F(RateRadS, omega_rad_s)      \
  F(U16, ttl_ms)

#define EBUG_RECORD_DriveEntry(F, A) \
  F(RobotId, robot_id)               \
  F(SpeedMmS, v_mm_s)                \
  F(RateRadS, omega_rad_s)

#define EBUG_RECORD_DriveBatch(F, A) \
  F(U16, ttl_ms)                     \
  A(DriveEntry, count, entries, core::kMaxRobots)

#define EBUG_RECORD_SensedRobot(F, A) \
  F(RobotId, robot_id)                \
  F(MmU16, range_mm)                  \
  F(AngleQ15, bearing_rad)            \
  F(AngleQ15, relative_heading_rad)

#define EBUG_RECORD_SensedObstacle(F, A) \
  F(MmU16, range_mm)                     \
  F(AngleQ15, bearing_rad)

#define EBUG_RECORD_Sense(F, A)                         \
  F(U32, capture_time_ms)                               \
  F(Bool, overflowed)                                   \
  A(SensedRobot, robot_count, robots, core::kMaxRobots) \
  A(SensedObstacle, obstacle_count, obstacles, core::kMaxObjects)

#define EBUG_RECORD_FormationShape(F, A) \
  F(ShapeIndex, shape_index)             \
  F(U8, table_count)                     \
  F(ShapeKindU8, kind)                   \
  F(U8, fp_count)                        \
  F(CoreShapeNested, custom)

#define EBUG_RECORD_Config(F, A) \
  F(RobotModeU8, mode)           \
  F(FpIndex, fp_index)           \
  F(ShapeIndex, shape_index)     \
  F(U8, control_rate_hz)         \
  F(U8, telemetry_rate_hz)       \
  F(U16, link_timeout_ms)

#define EBUG_RECORD_Goal(F, A) \
  F(F32, x_mm)                 \
  F(F32, y_mm)                 \
  F(AngleQ15, heading_rad)     \
  F(SpeedMmS, speed_mm_s)

// §4's "robot added": the robot `robot_id` joins the running formation (its controller's kJoin). The
// base station sends it, onboard, to a follower that lost its FP and now sees a robot holding one.
#define EBUG_RECORD_Join(F, A) F(RobotId, robot_id)

// The base station's word on each robot's newest signed counter it verified, so that a robot that
// booted takes a robot's PEER only above it (docs/protocol.md, "Signed messages").
#define EBUG_RECORD_CounterFloor(F, A) \
  F(RobotId, robot_id)                 \
  F(U32, counter)

#define EBUG_RECORD_CounterFloors(F, A) A(CounterFloor, count, floors, core::kMaxRobots)

#define EBUG_RECORD_ParamGet(F, A) F(ParamKeyU8, id)

#define EBUG_RECORD_ParamSet(F, A) \
  F(ParamKeyU8, id)                \
  F(F32, value)

#define EBUG_RECORD_ParamValue(F, A) \
  F(ParamKeyU8, id)                  \
  F(F32, value)                      \
  F(ParamResultU8, result)

#define EBUG_RECORD_ParamBlock(F, A) F(ParamsF32, params)

#define EBUG_RECORD_Telemetry(F, A) \
  F(U32, time_ms)                   \
  F(RobotModeU8, mode)              \
  F(FpIndex, fp_index)              \
  F(ShapeIndex, shape_index)        \
  F(SpeedMmS, v_mm_s)               \
  F(RateRadS, omega_rad_s)          \
  F(I32, left_steps)                \
  F(I32, right_steps)               \
  F(U16, rx_frames)                 \
  F(U16, rx_errors)                 \
  F(U16, rx_lost)                   \
  F(U16, tx_failures)               \
  F(CentiDegC, temperature_c)       \
  F(U16, battery_mv)                \
  F(U16, fault_flags)               \
  F(U16, rx_refused)

#define EBUG_RECORD_ScanBeam(F, A) F(MmU16, range_mm)

#define EBUG_RECORD_Scan(F, A)   \
  F(U32, capture_time_ms)        \
  F(AngleQ15, start_bearing_rad) \
  F(AngleQ15, step_rad)          \
  A(ScanBeam, beam_count, beams, kMaxScanBeams)

#define EBUG_RECORD_FragmentByte(F, A) F(U8, value)

#define EBUG_RECORD_Fragment(F, A) \
  F(U8, group)                     \
  F(U8, index)                     \
  F(U8, count)                     \
  F(U16, total_length)             \
  F(U16, offset)                   \
  A(FragmentByte, chunk_length, chunk, kMaxFragmentChunk)

// Records that messages.h declares as structs (the Core* ones exist in ebug::core).
#define EBUG_PROTOCOL_RECORDS(R) \
  R(Hello)                       \
  R(Ping)                        \
  R(Pong)                        \
  R(Stop)                        \
  R(Drive)                       \
  R(DriveEntry)                  \
  R(DriveBatch)                  \
  R(SensedRobot)                 \
  R(SensedObstacle)              \
  R(Sense)                       \
  R(FormationShape)              \
  R(Config)                      \
  R(Goal)                        \
  R(Join)                        \
  R(CounterFloor)                \
  R(CounterFloors)               \
  R(ParamGet)                    \
  R(ParamSet)                    \
  R(ParamValue)                  \
  R(ParamBlock)                  \
  R(Telemetry)                   \
  R(ScanBeam)                    \
  R(Scan)                        \
  R(FragmentByte)                \
  R(Fragment)

#define EBUG_CORE_RECORDS(R)                      \
  R(CorePeerMessage, core::PeerMessage)           \
  R(CorePeerMessageList, core::PeerMessageList)   \
  R(CoreLeaderConstraint, core::LeaderConstraint) \
  R(CoreFpSpec, core::FpSpec)                     \
  R(CoreShape, core::Shape)

// Every message: M(type id, Record, Name of MessageType::kName, json name). Type ids are stable;
// append new ones.
#define EBUG_MESSAGES(M)                                   \
  M(0x01, Hello, Hello, hello)                             \
  M(0x02, Ping, Ping, ping)                                \
  M(0x03, Pong, Pong, pong)                                \
  M(0x04, Stop, Stop, stop)                                \
  M(0x10, Drive, Drive, drive)                             \
  M(0x11, DriveBatch, DriveBatch, drive_batch)             \
  M(0x20, Sense, Sense, sense)                             \
  M(0x30, CorePeerMessageList, Peer, peer)                 \
  M(0x40, FormationShape, FormationShape, formation_shape) \
  M(0x41, Config, Config, config)                          \
  M(0x42, Goal, Goal, goal)                                \
  M(0x43, CounterFloors, CounterFloors, counter_floors)    \
  M(0x44, Join, Join, join)                                \
  M(0x50, ParamGet, ParamGet, param_get)                   \
  M(0x51, ParamSet, ParamSet, param_set)                   \
  M(0x52, ParamValue, ParamValue, param_value)             \
  M(0x53, ParamBlock, ParamBlock, param_block)             \
  M(0x60, Telemetry, Telemetry, telemetry)                 \
  M(0x70, Scan, Scan, scan)                                \
  M(0x7F, Fragment, Fragment, fragment)

#endif
