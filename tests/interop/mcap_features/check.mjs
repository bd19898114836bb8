#!/usr/bin/env node
// Opens MCAP files with @mcap/core and reports what it finds, one JSON line per file:
//
//   node check.mjs [--indexed] <file.mcap>...
//
// Every file is read front to back with McapStreamReader (CRCs validated, every record
// parsed); with --indexed also through its summary with McapIndexedReader (what
// Foxglove does on open), which must deliver the same messages in log-time order.
// Output: {file, ok, error, messages, schemas, channels, attachments, metadata,
// logTimeOrdered, indexedMessages}. Exit code 0 only when every file was ok.
import { readFileSync } from "node:fs";
import process from "node:process";

import decompressLZ4 from "@foxglove/wasm-lz4";
import * as zstd from "@foxglove/wasm-zstd";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";

const decompressHandlers = {
  zstd: (buffer, size) => zstd.decompress(buffer, Number(size)),
  lz4: (buffer, size) => decompressLZ4(buffer, Number(size)),
};

class BufferReadable {
  constructor(bytes) {
    this.bytes = bytes;
  }
  async size() {
    return BigInt(this.bytes.length);
  }
  async read(offset, size) {
    return this.bytes.subarray(Number(offset), Number(offset + size));
  }
}

async function checkFile(file, indexed) {
  const out = { file, ok: false, error: "", messages: 0, schemas: 0, channels: 0, attachments: 0, metadata: 0 };
  try {
    const bytes = new Uint8Array(readFileSync(file));
    const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true, includeChunks: false });
    stream.append(bytes);
    const schemas = new Set();
    const channels = new Set();
    let sawFooter = false;
    for (let rec; (rec = stream.nextRecord()) != undefined;) {
      if (rec.type === "Message") out.messages += 1;
      else if (rec.type === "Schema") schemas.add(rec.id);
      else if (rec.type === "Channel") channels.add(rec.id);
      else if (rec.type === "Attachment") out.attachments += 1;
      else if (rec.type === "Metadata") out.metadata += 1;
      else if (rec.type === "Footer") sawFooter = true;
    }
    if (!stream.done()) throw new Error("stream reader: the file ends inside a record");
    if (!sawFooter) throw new Error("stream reader: no footer");
    out.schemas = schemas.size;
    out.channels = channels.size;
    if (indexed) {
      const reader = await McapIndexedReader.Initialize({ readable: new BufferReadable(bytes), decompressHandlers });
      let n = 0;
      let last = -1n;
      out.logTimeOrdered = true;
      for await (const m of reader.readMessages({ validateCrcs: true })) {
        n += 1;
        if (m.logTime < last) out.logTimeOrdered = false;
        last = m.logTime;
      }
      out.indexedMessages = n;
      let attachments = 0;
      for await (const _ of reader.readAttachments()) attachments += 1;
      let metadata = 0;
      for await (const _ of reader.readMetadata()) metadata += 1;
      if (n !== out.messages) throw new Error(`indexed reader: ${n} messages, stream reader ${out.messages}`);
      if (!out.logTimeOrdered) throw new Error("indexed reader: log times out of order");
      if (attachments !== out.attachments || metadata !== out.metadata) {
        throw new Error("indexed reader: attachment or metadata count differs from the stream");
      }
      if (reader.statistics != undefined && reader.statistics.messageCount !== BigInt(n)) {
        throw new Error("statistics message count differs from the messages read");
      }
    }
    out.ok = true;
  } catch (err) {
    out.error = String(err?.message ?? err);
  }
  return out;
}

async function main() {
  const args = process.argv.slice(2);
  const indexed = args.includes("--indexed");
  const files = args.filter((a) => a !== "--indexed");
  if (files.length === 0) {
    process.stderr.write("usage: node check.mjs [--indexed] <file.mcap>...\n");
    process.exit(2);
  }
  await zstd.isLoaded;
  await decompressLZ4.isLoaded;
  let allOk = true;
  const lines = [];
  for (const file of files) {
    const r = await checkFile(file, indexed);
    allOk &&= r.ok;
    lines.push(JSON.stringify(r));
  }
  process.stdout.write(`${lines.join("\n")}\n`);
  process.exitCode = allOk ? 0 : 1;
}

main().catch((err) => {
  process.stderr.write(`${err?.stack ?? err}\n`);
  process.exitCode = 1;
});
