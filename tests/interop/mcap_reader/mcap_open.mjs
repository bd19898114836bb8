// The part every reader here shares: the command line (<file.mcap> [--last N]), the
// JSON form of decoded values, and opening an MCAP file with @mcap/core's indexed
// reader (zstd and lz4 chunks), so that each read_*.mjs is only its decoding.
import { open } from "node:fs/promises";
import process from "node:process";

import decompressLZ4 from "@foxglove/wasm-lz4";
import * as zstd from "@foxglove/wasm-zstd";
import { McapIndexedReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";

/// Parses `<file.mcap> [--last N]` (usage error: exit 2); `--last` defaults to 10.
export function parseArgs(script, { withLast = true } = {}) {
  const usage = (message) => {
    const last = withLast ? " [--last N]" : "";
    process.stderr.write(`${message}\nusage: node ${script} <file.mcap>${last}\n`);
    process.exit(2);
  };
  const args = process.argv.slice(2);
  if (args.length < 1) usage("missing file");
  const path = args[0];
  let last = 10;
  const lastIndex = args.indexOf("--last");
  if (withLast && lastIndex >= 0) {
    last = Number(args[lastIndex + 1]);
    if (!Number.isInteger(last) || last < 0) usage("--last needs a non-negative integer");
  }
  return { path, last };
}

/// JSON cannot hold BigInt (int64/uint64 fields) or typed arrays: strings and arrays.
export function toJson(value) {
  if (typeof value === "bigint") return value.toString();
  if (ArrayBuffer.isView(value)) return Array.from(value, toJson);
  if (Array.isArray(value)) return value.map(toJson);
  if (value !== null && typeof value === "object") {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, toJson(v)]));
  }
  return value;
}

/// Opens `path` and calls `body(reader)`; the file is closed whatever body does.
export async function withMcap(path, body) {
  await zstd.isLoaded;
  await decompressLZ4.isLoaded;
  const decompressHandlers = {
    zstd: (buffer, size) => zstd.decompress(buffer, Number(size)),
    lz4: (buffer, size) => decompressLZ4(buffer, Number(size)),
  };
  const handle = await open(path, "r");
  try {
    const reader = await McapIndexedReader.Initialize({
      readable: new FileHandleReadable(handle),
      decompressHandlers,
    });
    return await body(reader);
  } finally {
    await handle.close();
  }
}

/// Reads every message (CRCs validated) and decodes it with `decoders` (schema id ->
/// reader with readMessage(data)); `onMessage(message)` sees each one first. Returns per
/// topic: channel id, schema, encodings, metadata, count, decoded and the last `last`
/// decoded messages. Decoding failures go to `errors`.
export async function decodeTopics(reader, decoders, last, errors, onMessage = () => {}) {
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
  for await (const message of reader.readMessages({ validateCrcs: true })) {
    onMessage(message);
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
  return topics;
}

/// Runs main; prints the JSON and sets the exit code from its `errors`. exitCode, not
/// exit(): exit() can cut a large stdout write to a pipe short.
export function run(main, { indent = 1 } = {}) {
  main()
    .then((out) => {
      process.stdout.write(`${JSON.stringify(out, null, indent)}\n`);
      process.exitCode = out.errors.length === 0 ? 0 : 1;
    })
    .catch((err) => {
      process.stdout.write(`${JSON.stringify({ errors: [String(err?.stack ?? err)] })}\n`);
      process.exitCode = 1;
    });
}
