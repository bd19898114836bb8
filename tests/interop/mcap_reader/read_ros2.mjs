#!/usr/bin/env node
// Reads an MCAP file the way ROS 2 tooling does (Foxglove's ROS 2 decoders), for
// roverlink's `record --profile ros2` interop test.
//
//   node read_ros2.mjs <file.mcap> [--last N]
//
// Opens the file with @mcap/core's McapIndexedReader (CRCs validated), parses every
// `ros2idl` schema with @foxglove/ros2idl-parser (`ros2msg` with @foxglove/rosmsg) and
// decodes every message with @foxglove/rosmsg2-serialization's CDR reader. Prints one
// JSON object: profile, per topic its schema, encodings, channel metadata, count, how
// many decoded and the last N decoded messages. Exit code 0 only when the header says
// profile ros2, every channel has a ros2 schema, and every message decoded.
import { parseRos2idl } from "@foxglove/ros2idl-parser";
import { parse as parseRosmsg } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

import { decodeTopics, parseArgs, run, withMcap } from "./mcap_open.mjs";

async function main() {
  const { path, last } = parseArgs("read_ros2.mjs");
  const errors = [];
  return withMcap(path, async (reader) => {
    if (reader.header.profile !== "ros2") errors.push(`header profile is '${reader.header.profile}', not ros2`);
    const decoders = new Map();  // schema id -> MessageReader
    for (const schema of reader.schemasById.values()) {
      const text = new TextDecoder().decode(schema.data);
      try {
        if (schema.encoding === "ros2idl") {
          decoders.set(schema.id, new MessageReader(parseRos2idl(text)));
        } else if (schema.encoding === "ros2msg") {
          decoders.set(schema.id, new MessageReader(parseRosmsg(text, { ros2: true })));
        } else {
          errors.push(`schema ${schema.name}: encoding '${schema.encoding}' is not ros2idl or ros2msg`);
        }
      } catch (err) {
        errors.push(`schema ${schema.name}: ${err.message}`);
      }
    }
    for (const channel of reader.channelsById.values()) {
      if (!reader.schemasById.has(channel.schemaId)) errors.push(`${channel.topic}: no schema`);
    }
    const topics = await decodeTopics(reader, decoders, last, errors);
    for (const [topic, entry] of Object.entries(topics)) {
      if (entry.decoded !== entry.count) errors.push(`${topic}: ${entry.decoded} of ${entry.count} decoded`);
    }
    return { file: path, profile: reader.header.profile, library: reader.header.library, topics, errors };
  });
}

run(main);
