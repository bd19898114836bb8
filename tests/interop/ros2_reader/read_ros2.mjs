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
import { open } from "node:fs/promises";
import process from "node:process";

import { parseRos2idl } from "@foxglove/ros2idl-parser";
import { parse as parseRosmsg } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import decompressLZ4 from "@foxglove/wasm-lz4";
import * as zstd from "@foxglove/wasm-zstd";
import { McapIndexedReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";

function usage(message) {
  process.stderr.write(`${message}\nusage: node read_ros2.mjs <file.mcap> [--last N]\n`);
  process.exit(2);
}

// JSON cannot hold BigInt or typed arrays: strings and arrays.
function toJson(value) {
  if (typeof value === "bigint") return value.toString();
  if (ArrayBuffer.isView(value)) return Array.from(value, toJson);
  if (Array.isArray(value)) return value.map(toJson);
  if (value !== null && typeof value === "object") {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, toJson(v)]));
  }
  return value;
}

async function main() {
  const args = process.argv.slice(2);
  if (args.length < 1) usage("missing file");
  const path = args[0];
  let last = 10;
  const lastIndex = args.indexOf("--last");
  if (lastIndex >= 0) {
    last = Number(args[lastIndex + 1]);
    if (!Number.isInteger(last) || last < 0) usage("--last needs a non-negative integer");
  }
  await zstd.isLoaded;
  await decompressLZ4.isLoaded;
  const decompressHandlers = {
    zstd: (buffer, size) => zstd.decompress(buffer, Number(size)),
    lz4: (buffer, size) => decompressLZ4(buffer, Number(size)),
  };
  const handle = await open(path, "r");
  const errors = [];
  try {
    const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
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
    const topics = {};
    for (const channel of reader.channelsById.values()) {
      const schema = reader.schemasById.get(channel.schemaId);
      if (schema == undefined) errors.push(`${channel.topic}: no schema`);
      topics[channel.topic] = {
        schemaName: schema?.name ?? "",
        schemaEncoding: schema?.encoding ?? "",
        messageEncoding: channel.messageEncoding,
        metadata: Object.fromEntries(channel.metadata),
        count: 0,
        decoded: 0,
        lastMessages: [],
      };
    }
    for await (const message of reader.readMessages({ validateCrcs: true })) {
      const channel = reader.channelsById.get(message.channelId);
      const entry = topics[channel.topic];
      entry.count += 1;
      const decoder = decoders.get(channel.schemaId);
      if (decoder == undefined) continue;
      try {
        const decoded = decoder.readMessage(message.data);
        entry.decoded += 1;
        entry.lastMessages.push({ logTime: message.logTime.toString(), message: toJson(decoded) });
        if (entry.lastMessages.length > last) entry.lastMessages.shift();
      } catch (err) {
        errors.push(`${channel.topic} message ${message.sequence}: ${err.message}`);
      }
    }
    for (const [topic, entry] of Object.entries(topics)) {
      if (entry.decoded !== entry.count) errors.push(`${topic}: ${entry.decoded} of ${entry.count} decoded`);
    }
    const out = { file: path, profile: reader.header.profile, library: reader.header.library, topics, errors };
    process.stdout.write(`${JSON.stringify(out, null, 1)}\n`);
  } finally {
    await handle.close();
  }
  process.exitCode = errors.length === 0 ? 0 : 1;
}

main().catch((err) => {
  process.stdout.write(`${JSON.stringify({ errors: [String(err?.stack ?? err)] })}\n`);
  process.exitCode = 1;
});
