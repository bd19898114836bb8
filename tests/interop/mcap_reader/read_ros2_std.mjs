#!/usr/bin/env node
// Independent ROS 2 decoder for roverlink interop tests.
//
//   node read_ros2_std.mjs <file.mcap>
//
// Either profile: the DDS topic names of a dds recording (rt/odom) or the ROS topic
// names of a ros2 one (/odom); the output names them by their DDS topic either way.
// Opens a recording with @mcap/core and decodes the vehicle's ROS 2 standard topics
// with Foxglove's ROS 2 CDR deserializer (@foxglove/rosmsg2-serialization) and the
// standard message definitions of @foxglove/rosmsg-msgs-common (ROS 2 Humble): the
// recording's own schemas are not used, so this checks the wire layout against ROS 2's
// definitions. Prints one JSON object:
//   counts            decoded messages per topic
//   odom              every rt/odom: stamp (s and ns), position, orientation, covariance diagonals
//   tf                every rt/tf: stamp + transforms; tf_static: transforms
//   joint_states      every rt/joint_states: stamp, name, position, velocity
//   diagnostics       the last rt/diagnostics (statuses with level, name, values)
//   robot_description the URDF text
//   errors            decode errors (exit code 1 when any, or a topic is missing)
import { ros2humble } from "@foxglove/rosmsg-msgs-common";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

import { parseArgs, run, withMcap } from "./mcap_open.mjs";

const TOPICS = {
  "rt/odom": "nav_msgs/Odometry",
  "rt/tf": "tf2_msgs/TFMessage",
  "rt/tf_static": "tf2_msgs/TFMessage",
  "rt/joint_states": "sensor_msgs/JointState",
  "rt/diagnostics": "diagnostic_msgs/DiagnosticArray",
  "rt/robot_description": "std_msgs/String",
  "rt/cmd_vel": "geometry_msgs/TwistStamped",
};

function readerFor(type) {
  const root = ros2humble[type];
  if (!root) throw new Error(`no standard definition for ${type}`);
  // The root first, then every definition it may refer to.
  const others = Object.values(ros2humble).filter((d) => d !== root);
  return new MessageReader([root, ...others]);
}

const stamp = (h) => h.stamp.sec + h.stamp.nanosec * 1e-9;
const stampNs = (h) => (BigInt(h.stamp.sec) * 1000000000n + BigInt(h.stamp.nanosec)).toString();
const diag6 = (c) => [0, 7, 14, 21, 28, 35].map((i) => c[i]);
const tfOut = (t) => ({
  parent: t.header.frame_id,
  child: t.child_frame_id,
  t: [t.transform.translation.x, t.transform.translation.y, t.transform.translation.z],
  q: [t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w],
});

async function main() {
  const { path } = parseArgs("read_ros2_std.mjs", { withLast: false });
  const out = { counts: {}, odom: [], tf: [], tf_static: [], joint_states: [], diagnostics: null,
                robot_description: null, cmd_vel: 0, errors: [] };
  await withMcap(path, async (reader) => {
    const channels = new Map();
    for (const ch of reader.channelsById.values()) {
      const topic = ch.topic.startsWith("/") ? `rt${ch.topic}` : ch.topic;
      const type = TOPICS[topic];
      if (type) channels.set(ch.id, { topic, reader: readerFor(type) });
    }
    for await (const m of reader.readMessages()) {
      const ch = channels.get(m.channelId);
      if (!ch) continue;
      let msg;
      try {
        msg = ch.reader.readMessage(m.data);
      } catch (e) {
        out.errors.push(`${ch.topic}: ${e.message}`);
        continue;
      }
      out.counts[ch.topic] = (out.counts[ch.topic] ?? 0) + 1;
      switch (ch.topic) {
        case "rt/odom":
          out.odom.push({
            stamp: stamp(msg.header), stamp_ns: stampNs(msg.header), frame: msg.header.frame_id, child: msg.child_frame_id,
            p: [msg.pose.pose.position.x, msg.pose.pose.position.y, msg.pose.pose.position.z],
            q: [msg.pose.pose.orientation.x, msg.pose.pose.orientation.y,
                msg.pose.pose.orientation.z, msg.pose.pose.orientation.w],
            pose_var: diag6(Array.from(msg.pose.covariance)),
            twist_vx: msg.twist.twist.linear.x,
            twist_var: diag6(Array.from(msg.twist.covariance)),
          });
          break;
        case "rt/tf":
          out.tf.push({ stamp_ns: stampNs(msg.transforms[0].header), transforms: msg.transforms.map(tfOut) });
          break;
        case "rt/tf_static":
          out.tf_static = msg.transforms.map(tfOut);
          break;
        case "rt/joint_states":
          out.joint_states.push({ stamp_ns: stampNs(msg.header), name: msg.name,
                                  position: Array.from(msg.position), velocity: Array.from(msg.velocity) });
          break;
        case "rt/diagnostics":
          out.diagnostics = msg.status.map((s) => ({ level: s.level, name: s.name, message: s.message,
                                                     hardware_id: s.hardware_id,
                                                     values: Object.fromEntries(s.values.map((kv) => [kv.key, kv.value])) }));
          break;
        case "rt/robot_description":
          out.robot_description = msg.data;
          break;
        case "rt/cmd_vel":
          out.cmd_vel += 1;
          break;
      }
    }
  });
  for (const topic of ["rt/odom", "rt/tf", "rt/tf_static", "rt/joint_states", "rt/diagnostics", "rt/robot_description"]) {
    if (!out.counts[topic]) out.errors.push(`${topic}: no message decoded`);
  }
  return out;
}

run(main, { indent: 0 });
