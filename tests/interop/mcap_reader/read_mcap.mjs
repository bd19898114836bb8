#!/usr/bin/env node
// Independent MCAP reader for roverlink interop tests.
//
//   node read_mcap.mjs <file.mcap> [--last N]
//
// Opens the file with @mcap/core's McapIndexedReader (summary + chunk indexes, CRCs
// validated), checks the Statistics record against the messages actually read, and
// decodes every message whose schema encoding is "omgidl" with Foxglove's OMG IDL CDR
// deserializer. Prints one JSON object; exit code 0 only if the summary is consistent
// and every omgidl message decoded.
import { open } from "node:fs/promises";
import process from "node:process";

import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import decompressLZ4 from "@foxglove/wasm-lz4";
import * as zstd from "@foxglove/wasm-zstd";
import { McapIndexedReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";

function usage(message) {
  process.stderr.write(`${message}\nusage: node read_mcap.mjs <file.mcap> [--last N]\n`);
  process.exit(2);
}

// JSON cannot hold BigInt (int64/uint64 fields) or typed arrays: strings and arrays.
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
    const reader = await McapIndexedReader.Initialize({
      readable: new FileHandleReadable(handle),
      decompressHandlers,
    });

    const decoders = new Map();  // schema id -> MessageReader
    for (const schema of reader.schemasById.values()) {
      if (schema.encoding !== "omgidl") continue;
      try {
        const text = new TextDecoder().decode(schema.data);
        decoders.set(schema.id, new MessageReader(schema.name, parseIDL(text)));
      } catch (err) {
        errors.push(`schema ${schema.name}: ${err.message}`);
      }
    }

    const topics = {};
    for (const channel of reader.channelsById.values()) {
      const schema = reader.schemasById.get(channel.schemaId);
      topics[channel.topic] = {
        channelId: channel.id,
        schemaName: schema?.name ?? "",
        schemaEncoding: schema?.encoding ?? "",
        messageEncoding: channel.messageEncoding,
        metadata: Object.fromEntries(channel.metadata),
        count: 0,
        decoded: 0,
        lastMessages: [],
      };
    }

    const countsByChannel = new Map();
    let total = 0;
    let previousLogTime = -1n;
    let ordered = true;
    for await (const message of reader.readMessages({ validateCrcs: true })) {
      total += 1;
      if (message.logTime < previousLogTime) ordered = false;
      previousLogTime = message.logTime;
      countsByChannel.set(message.channelId, (countsByChannel.get(message.channelId) ?? 0) + 1);
      const channel = reader.channelsById.get(message.channelId);
      const entry = topics[channel.topic];
      entry.count += 1;
      const decoder = decoders.get(channel.schemaId);
      if (decoder == undefined) continue;
      try {
        const decoded = decoder.readMessage(message.data);
        entry.decoded += 1;
        entry.lastMessages.push({
          logTime: message.logTime.toString(),
          publishTime: message.publishTime.toString(),
          sequence: message.sequence,
          message: toJson(decoded),
        });
        if (entry.lastMessages.length > last) entry.lastMessages.shift();
      } catch (err) {
        errors.push(`${channel.topic} message ${message.sequence}: ${err.message}`);
      }
    }

    const stats = reader.statistics;
    const summary = {
      hasStatistics: stats != undefined,
      messageCount: stats?.messageCount.toString() ?? null,
      chunkCount: stats?.chunkCount ?? null,
      chunkIndexes: reader.chunkIndexes.length,
      channelMessageCounts: stats
        ? Object.fromEntries([...stats.channelMessageCounts].map(([id, n]) => [id, n.toString()]))
        : {},
    };
    let summaryMatches = stats != undefined && stats.messageCount === BigInt(total) && ordered;
    if (stats != undefined) {
      for (const [id, n] of stats.channelMessageCounts) {
        if (BigInt(countsByChannel.get(id) ?? 0) !== n) summaryMatches = false;
      }
    }
    if (!summaryMatches) errors.push("statistics do not match the messages read (or log times out of order)");

    const out = {
      file: path,
      profile: reader.header.profile,
      library: reader.header.library,
      messagesRead: total,
      logTimeOrdered: ordered,
      summary,
      summaryMatches,
      topics,
      errors,
    };
    process.stdout.write(`${JSON.stringify(out, null, 1)}\n`);
  } finally {
    await handle.close();
  }
  // exitCode, not exit(): exit() can cut a large stdout write to a pipe short.
  process.exitCode = errors.length === 0 ? 0 : 1;
}

main().catch((err) => {
  process.stdout.write(`${JSON.stringify({ errors: [String(err?.stack ?? err)] })}\n`);
  process.exitCode = 1;
});
