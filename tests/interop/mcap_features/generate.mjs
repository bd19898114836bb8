#!/usr/bin/env node
// Writes MCAP files that cover the specification's optional features, record by record
// with @mcap/core's McapRecordBuilder and McapChunkBuilder (no roverlink code), and a
// manifest of what each holds, for the C++ reader tests (bridge/mcap/test).
//
//   node generate.mjs <output-dir>
//
// Features, crossed: data layout (messages outside chunks; chunks stored / zstd / lz4,
// each with and without message indexes) x every subset of the six summary groups
// (schemas, channels, chunk indexes, attachment indexes, metadata indexes, statistics)
// plus "no summary at all", with padded records (longer than the fields a reader
// knows), unknown opcodes (in the data section, inside chunks and in the summary) and
// out-of-order log times (within and across chunks) cycling through all 8 combinations;
// and every layout x those 8 combinations with the full summary. Every file has a
// schema-less channel (schema id 0), schemas and channels repeated in every chunk that
// uses them and in the summary, attachments and metadata, summary offsets when there is
// a summary, and real CRCs. Deterministic (a seeded generator): the same files each run.
//
// Manifest (manifest.json): [{file, features, messages: [...in log-time order, ties in
// file order], schemas, channels, attachments, metadata}], each record with `end`, the
// file offset where the record that carries it ends (what survives a truncation there).
import { mkdirSync, writeFileSync } from "node:fs";
import path from "node:path";
import process from "node:process";

import * as zstd from "@foxglove/wasm-zstd";
import { McapChunkBuilder, McapRecordBuilder } from "@mcap/core";

// CRC-32 (IEEE), for chunk / attachment / data / summary CRCs.
const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let i = 0; i < 256; i++) {
    let c = i;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[i] = c >>> 0;
  }
  return t;
})();
function crc32(bytes, start = 0, end = bytes.length) {
  let c = 0xffffffff;
  for (let i = start; i < end; i++) c = CRC_TABLE[(c ^ bytes[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

// xxHash32 of a short input (< 16 bytes), for the LZ4 frame header checksum.
function xxh32Short(bytes) {
  const P1 = 2654435761;
  const P2 = 2246822519;
  const P3 = 3266489917;
  const P4 = 668265263;
  const P5 = 374761393;
  const rotl = (x, r) => ((x << r) | (x >>> (32 - r))) >>> 0;
  let h = (P5 + bytes.length) >>> 0;
  let i = 0;
  for (; i + 4 <= bytes.length; i += 4) {
    const v = (bytes[i] | (bytes[i + 1] << 8) | (bytes[i + 2] << 16) | (bytes[i + 3] << 24)) >>> 0;
    h = (h + Math.imul(v, P3)) >>> 0;
    h = Math.imul(rotl(h, 17), P4) >>> 0;
  }
  for (; i < bytes.length; i++) {
    h = (h + Math.imul(bytes[i], P5)) >>> 0;
    h = Math.imul(rotl(h, 11), P1) >>> 0;
  }
  h ^= h >>> 15;
  h = Math.imul(h, P2) >>> 0;
  h ^= h >>> 13;
  h = Math.imul(h, P3) >>> 0;
  h ^= h >>> 16;
  return h >>> 0;
}

// An LZ4 frame of stored (uncompressed) blocks: a valid frame any LZ4 decoder reads;
// there is no LZ4 compressor among the test tools, and the framing is what is tested.
function lz4StoredFrame(data) {
  const descriptor = Uint8Array.of(0x60, 0x70);  // version 1, independent blocks; 4 MiB blocks
  const hc = (xxh32Short(descriptor) >>> 8) & 0xff;
  const blockMax = 4 << 20;
  const parts = [Uint8Array.of(0x04, 0x22, 0x4d, 0x18), descriptor, Uint8Array.of(hc)];
  for (let off = 0; off < data.length; off += blockMax) {
    const block = data.subarray(off, Math.min(data.length, off + blockMax));
    const size = new Uint8Array(4);
    new DataView(size.buffer).setUint32(0, (block.length | 0x80000000) >>> 0, true);
    parts.push(size, block);
  }
  parts.push(new Uint8Array(4));  // end mark
  const out = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
  let at = 0;
  for (const p of parts) {
    out.set(p, at);
    at += p.length;
  }
  return out;
}

function makeRng(seed) {
  let s = seed >>> 0;
  return () => {
    s = (Math.imul(s, 1664525) + 1013904223) >>> 0;
    return s / 4294967296;
  };
}

const LAYOUTS = [
  { name: "unchunked", chunked: false },
  { name: "stored_indexed", chunked: true, compression: "", messageIndexes: true },
  { name: "stored_noindex", chunked: true, compression: "", messageIndexes: false },
  { name: "zstd_indexed", chunked: true, compression: "zstd", messageIndexes: true },
  { name: "zstd_noindex", chunked: true, compression: "zstd", messageIndexes: false },
  { name: "lz4_indexed", chunked: true, compression: "lz4", messageIndexes: true },
  { name: "lz4_noindex", chunked: true, compression: "lz4", messageIndexes: false },
];
const GROUPS = ["schemas", "channels", "chunkIndexes", "attachmentIndexes", "metadataIndexes", "statistics"];
const ALL_GROUPS = (1 << GROUPS.length) - 1;

const encoder = new TextEncoder();
const SCHEMAS = [
  { id: 1, name: "pkg/msg/Alpha", encoding: "ros2msg", data: encoder.encode("int64 stamp\nfloat64 value\n") },
  { id: 2, name: "pkg::msg::Beta", encoding: "omgidl", data: encoder.encode("module pkg { module msg { struct Beta { int32 a; }; }; };") },
  // Repeated in another encoding's slot: id 7 is used by no channel (still kept).
  { id: 7, name: "pkg/msg/Unused", encoding: "ros2msg", data: encoder.encode("uint8 x\n") },
];
const CHANNELS = [
  { id: 1, schemaId: 1, topic: "/alpha", messageEncoding: "cdr", metadata: new Map([["offered_qos_profiles", "- history: 3\n"]]) },
  { id: 2, schemaId: 2, topic: "/beta", messageEncoding: "cdr", metadata: new Map() },
  { id: 5, schemaId: 0, topic: "/raw", messageEncoding: "application/octet-stream", metadata: new Map([["k", "v"]]) },
];
const UNKNOWN_OPCODE = 0x80;  // application-defined range: readers must skip it

function buildFile({ layout, groups, pad, unknown, outOfOrder, seed }) {
  const rng = makeRng(seed);
  const b = new McapRecordBuilder({ padRecords: pad });
  const rec = { messages: [], schemas: [], channels: [], attachments: [], metadata: [] };
  const firstEnd = { schemas: new Map(), channels: new Map() };
  const noteSchema = (s, end) => {
    if (!firstEnd.schemas.has(s.id)) firstEnd.schemas.set(s.id, end);
  };
  const noteChannel = (c, end) => {
    if (!firstEnd.channels.has(c.id)) firstEnd.channels.set(c.id, end);
  };
  // An unknown record: opcode, uint64 length, content.
  const unknownRecord = (n) => {
    const r = new Uint8Array(9 + n);
    r[0] = UNKNOWN_OPCODE;
    new DataView(r.buffer).setBigUint64(1, BigInt(n), true);
    for (let i = 0; i < n; i++) r[9 + i] = (i * 37) & 0xff;
    return r;
  };
  // McapRecordBuilder has no raw-record writer: unknown records go through a second
  // buffer that is spliced in (the builder only appends, so offsets stay valid).
  const parts = [];
  let flushedLength = 0;
  const flushBuilder = () => {
    parts.push(b.buffer.slice());
    flushedLength += b.length;
    b.reset();
  };
  const offset = () => BigInt(flushedLength + b.length);
  const writeUnknown = (n) => {
    flushBuilder();
    const r = unknownRecord(n);
    parts.push(r);
    flushedLength += r.length;
  };

  b.writeMagic();
  b.writeHeader({ profile: "", library: "@mcap/core McapRecordBuilder (roverlink feature files)" });
  if (unknown) writeUnknown(5);

  // Messages: 3 channels, 48 messages, log times rising (or shuffled in windows).
  const messageCount = 48;
  let t = 1_000_000_000n;
  const msgs = [];
  for (let i = 0; i < messageCount; i++) {
    t += BigInt(1 + Math.floor(rng() * 1000));
    const channel = CHANNELS[i % CHANNELS.length];
    const size = Math.floor(rng() * 40);
    const data = new Uint8Array(size);
    for (let k = 0; k < size; k++) data[k] = Math.floor(rng() * 256);
    msgs.push({ channelId: channel.id, sequence: i, logTime: t, publishTime: t - 7n, data });
  }
  if (outOfOrder) {
    // Swap within windows of 5 and move a few messages far back (across chunks).
    for (let i = 0; i + 4 < msgs.length; i += 5) {
      const a = msgs[i].logTime;
      msgs[i].logTime = msgs[i + 3].logTime;
      msgs[i + 3].logTime = a;
    }
    for (const i of [13, 29, 41]) msgs[i].logTime = msgs[i].logTime - 20_000n;
  }

  const chunkIndexes = [];
  const attachmentIndexes = [];
  const metadataIndexes = [];
  const writeAttachment = (k) => {
    const a = {
      name: `att_${k}.bin`,
      logTime: BigInt(k),
      createTime: BigInt(100 + k),
      mediaType: "application/octet-stream",
      data: Uint8Array.from({ length: 10 + k }, (_, i) => (i * 11 + k) & 0xff),
    };
    const start = offset();
    b.writeAttachment(a);
    const end = offset();
    attachmentIndexes.push({
      offset: start, length: end - start, logTime: a.logTime, createTime: a.createTime,
      dataSize: BigInt(a.data.length), name: a.name, mediaType: a.mediaType,
    });
    rec.attachments.push({ name: a.name, mediaType: a.mediaType, logTime: a.logTime.toString(),
      createTime: a.createTime.toString(), data: Array.from(a.data), end: Number(end) });
  };
  const writeMetadata = (k) => {
    const m = { name: `meta_${k}`, metadata: new Map([["key", `value ${k}`], ["n", String(k)]]) };
    const start = offset();
    b.writeMetadata(m);
    const end = offset();
    metadataIndexes.push({ offset: start, length: end - start, name: m.name });
    rec.metadata.push({ name: m.name, metadata: Object.fromEntries(m.metadata), end: Number(end) });
  };

  writeMetadata(0);
  const perChunk = 8;
  for (let c = 0; c * perChunk < msgs.length; c++) {
    const group = msgs.slice(c * perChunk, (c + 1) * perChunk);
    if (c === 2) writeAttachment(0);
    if (!layout.chunked) {
      if (c === 0 || c === 3) {
        // Schemas and channels precede their messages, and are repeated later.
        for (const s of SCHEMAS) { b.writeSchema(s); noteSchema(s, Number(offset())); }
        for (const ch of CHANNELS) { b.writeChannel(ch); noteChannel(ch, Number(offset())); }
      }
      for (const m of group) {
        b.writeMessage(m);
        rec.messages.push({ ...m, end: Number(offset()) });
        if (unknown && m.sequence === 9) writeUnknown(3);
      }
      continue;
    }
    const chunk = new McapChunkBuilder({ useMessageIndex: layout.messageIndexes });
    // Every chunk repeats the schemas and channels its messages use.
    const used = new Set(group.map((m) => m.channelId));
    for (const ch of CHANNELS) {
      if (!used.has(ch.id)) continue;
      const s = SCHEMAS.find((x) => x.id === ch.schemaId);
      if (s) chunk.addSchema(s);
      chunk.addChannel(ch);
    }
    for (const m of group) chunk.addMessage(m);
    let records = chunk.buffer.slice();
    if (unknown && c === 1) {
      const r = unknownRecord(4);
      const merged = new Uint8Array(records.length + r.length);
      merged.set(r, 0);  // first record of the chunk
      merged.set(records, r.length);
      records = merged;
    }
    const stored = layout.compression === "zstd" ? zstd.compress(records, 3)
      : layout.compression === "lz4" ? lz4StoredFrame(records) : records;
    const chunkStart = offset();
    b.writeChunk({
      messageStartTime: chunk.messageStartTime,
      messageEndTime: chunk.messageEndTime,
      uncompressedSize: BigInt(records.length),
      uncompressedCrc: crc32(records),
      compression: layout.compression,
      records: stored,
    });
    const chunkEnd = offset();
    for (const ch of CHANNELS) {
      if (!used.has(ch.id)) continue;
      const s = SCHEMAS.find((x) => x.id === ch.schemaId);
      if (s) noteSchema(s, Number(chunkEnd));
      noteChannel(ch, Number(chunkEnd));
    }
    for (const m of group) rec.messages.push({ ...m, end: Number(chunkEnd) });
    const messageIndexOffsets = new Map();
    if (layout.messageIndexes) {
      for (const index of chunk.indices) {
        messageIndexOffsets.set(index.channelId, offset());
        b.writeMessageIndex(index);
      }
    }
    chunkIndexes.push({
      messageStartTime: chunk.messageStartTime, messageEndTime: chunk.messageEndTime,
      chunkStartOffset: chunkStart, chunkLength: chunkEnd - chunkStart, messageIndexOffsets,
      messageIndexLength: offset() - chunkEnd, compression: layout.compression,
      compressedSize: BigInt(stored.length), uncompressedSize: BigInt(records.length),
    });
    if (unknown && c === 3) writeUnknown(6);
  }
  writeAttachment(1);
  writeMetadata(1);
  if (layout.chunked) {
    // Schema 7 is used by no channel, so no chunk carries it: it sits in the data section.
    b.writeSchema(SCHEMAS[2]);
    noteSchema(SCHEMAS[2], Number(offset()));
  }

  // Data End with the CRC of everything before it.
  flushBuilder();
  const dataBytes = concat(parts);
  parts.length = 0;
  parts.push(dataBytes);
  b.writeDataEnd({ dataSectionCrc: crc32(dataBytes) });

  const summary = groups !== null;
  let summaryStart = 0n;
  let summaryOffsetStart = 0n;
  if (summary) {
    summaryStart = offset();
    const has = (g) => (groups & (1 << GROUPS.indexOf(g))) !== 0;
    const groupStarts = [];
    const group = (opcode, fn) => {
      const start = offset();
      fn();
      groupStarts.push({ groupOpcode: opcode, groupStart: start, groupLength: offset() - start });
    };
    if (has("schemas")) group(0x03, () => SCHEMAS.forEach((s) => b.writeSchema(s)));
    if (has("channels")) group(0x04, () => CHANNELS.forEach((c) => b.writeChannel(c)));
    if (has("chunkIndexes") && chunkIndexes.length > 0) group(0x08, () => chunkIndexes.forEach((c) => b.writeChunkIndex(c)));
    if (has("attachmentIndexes")) group(0x0a, () => attachmentIndexes.forEach((a) => b.writeAttachmentIndex(a)));
    if (has("metadataIndexes")) group(0x0d, () => metadataIndexes.forEach((m) => b.writeMetadataIndex(m)));
    if (has("statistics")) {
      group(0x0b, () => {
        const counts = new Map();
        for (const m of msgs) counts.set(m.channelId, (counts.get(m.channelId) ?? 0n) + 1n);
        const times = msgs.map((m) => m.logTime);
        b.writeStatistics({
          messageCount: BigInt(msgs.length), schemaCount: SCHEMAS.length, channelCount: CHANNELS.length,
          attachmentCount: attachmentIndexes.length, metadataCount: metadataIndexes.length,
          chunkCount: chunkIndexes.length,
          messageStartTime: times.reduce((a, x) => (x < a ? x : a)),
          messageEndTime: times.reduce((a, x) => (x > a ? x : a)),
          channelMessageCounts: counts,
        });
      });
    }
    if (unknown) writeUnknown(2);
    summaryOffsetStart = offset();
    for (const g of groupStarts) b.writeSummaryOffset(g);
  }
  // The summary CRC covers summary start .. the footer's summary_offset_start field.
  const footer = { summaryStart, summaryOffsetStart, summaryCrc: 0 };
  if (summary) {
    const probe = new McapRecordBuilder();
    probe.writeFooter(footer);
    flushBuilder();
    const all = concat(parts);
    const footerHead = probe.buffer.subarray(0, 1 + 8 + 8 + 8);
    const covered = concat([all.subarray(Number(summaryStart)), footerHead]);
    footer.summaryCrc = crc32(covered);
    parts.length = 0;
    parts.push(all);
  }
  b.writeFooter(footer);
  b.writeMagic();
  flushBuilder();
  const bytes = concat(parts);

  // Expected content, as a reader must deliver it.
  const ordered = rec.messages
    .map((m, i) => ({ m, i }))
    .sort((x, y) => (x.m.logTime < y.m.logTime ? -1 : x.m.logTime > y.m.logTime ? 1 : x.i - y.i))
    .map(({ m }) => ({
      channelId: m.channelId, sequence: m.sequence, logTime: m.logTime.toString(),
      publishTime: m.publishTime.toString(), data: Array.from(m.data), end: m.end,
    }));
  rec.schemas = SCHEMAS.map((s) => ({ id: s.id, name: s.name, encoding: s.encoding,
    data: new TextDecoder().decode(s.data), end: firstEnd.schemas.get(s.id) ?? bytes.length }));
  rec.channels = CHANNELS.map((c) => ({ id: c.id, schemaId: c.schemaId, topic: c.topic,
    messageEncoding: c.messageEncoding, metadata: Object.fromEntries(c.metadata),
    end: firstEnd.channels.get(c.id) ?? bytes.length }));
  return { bytes, expected: { ...rec, messages: ordered } };
}

function concat(arrays) {
  const out = new Uint8Array(arrays.reduce((n, a) => n + a.length, 0));
  let at = 0;
  for (const a of arrays) {
    out.set(a, at);
    at += a.length;
  }
  return out;
}

async function main() {
  const outDir = process.argv[2];
  if (!outDir) {
    process.stderr.write("usage: node generate.mjs <output-dir>\n");
    process.exit(2);
  }
  await zstd.isLoaded;
  mkdirSync(outDir, { recursive: true });
  const specs = [];
  let n = 0;
  for (const layout of LAYOUTS) {
    // Every subset of the summary groups, and no summary (null).
    for (const groups of [null, ...Array.from({ length: ALL_GROUPS + 1 }, (_, g) => g)]) {
      const k = n++;
      specs.push({ layout, groups, pad: (k & 1) !== 0, unknown: (k & 2) !== 0, outOfOrder: (k & 4) !== 0 });
    }
    for (let k = 0; k < 8; k++) {
      n++;
      specs.push({ layout, groups: ALL_GROUPS, pad: (k & 1) !== 0, unknown: (k & 2) !== 0, outOfOrder: (k & 4) !== 0 });
    }
  }
  const manifest = [];
  specs.forEach((spec, i) => {
    const groupNames = spec.groups === null ? "nosummary"
      : GROUPS.filter((_, g) => (spec.groups & (1 << g)) !== 0).join("+") || "emptysummary";
    const features = [spec.layout.name, groupNames, spec.pad ? "padded" : "", spec.unknown ? "unknown_ops" : "",
      spec.outOfOrder ? "out_of_order" : ""].filter((x) => x !== "").join(",");
    const file = `f${String(i).padStart(3, "0")}.mcap`;
    const { bytes, expected } = buildFile({ ...spec, seed: 1000 + i });
    writeFileSync(path.join(outDir, file), bytes);
    manifest.push({ file, features, size: bytes.length, ...expected });
  });
  writeFileSync(path.join(outDir, "manifest.json"), JSON.stringify(manifest));
  process.stdout.write(`${manifest.length} files in ${outDir}\n`);
}

main().catch((err) => {
  process.stderr.write(`${err?.stack ?? err}\n`);
  process.exitCode = 1;
});
