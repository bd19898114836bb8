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
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

import { decodeTopics, parseArgs, run, withMcap } from "./mcap_open.mjs";

async function main() {
  const { path, last } = parseArgs("read_mcap.mjs");
  const errors = [];
  return withMcap(path, async (reader) => {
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

    const countsByChannel = new Map();
    let total = 0;
    let previousLogTime = -1n;
    let ordered = true;
    const topics = await decodeTopics(reader, decoders, last, errors, (message) => {
      total += 1;
      if (message.logTime < previousLogTime) ordered = false;
      previousLogTime = message.logTime;
      countsByChannel.set(message.channelId, (countsByChannel.get(message.channelId) ?? 0) + 1);
    });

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
    return out;
  });
}

run(main);
