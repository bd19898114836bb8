#!/usr/bin/env node
// Foxglove WebSocket test client for `rover-bridge live`, on Foxglove's own protocol
// client (@foxglove/ws-protocol) and OMG IDL CDR decoder (@foxglove/omgidl-*).
//
//   node ws_client.mjs --url ws://127.0.0.1:PORT --mode MODE --out result.json [options]
//
// Modes (each writes one JSON object to --out, then exits 0; exit 1 on a failure to
// connect or decode):
//   watch    subscribe to --topics (comma-separated) for --seconds; per-topic counts,
//            rates, decode errors, the last decoded state; --stall-after/--stall-for
//            pause reading the socket (TCP backpressure) for a while.
//   publish  advertise --publish-topic (--encoding json|cdr) and send a twist (--vx) at
//            20 Hz for --seconds while watching rt/rover/state.
//   bad      send every kind of bad input in turn and record the status replies.
//   bench    --connections N clients subscribe to rt/rover/state; latency of each
//            sample = receive wall time - its stamp_ns (same machine clock).
// --origin ORIGIN sends that Origin header, as a browser page of that site would. A
// handshake the server refuses fails with its HTTP status in "failure"
// ("Unexpected server response: 401"). --cert FILE --key FILE present a TLS client
// certificate (a server with --tls-client-ca asks for one).
import { readFileSync, writeFileSync } from "node:fs";
import process from "node:process";
import { performance } from "node:perf_hooks";

import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader, MessageWriter } from "@foxglove/omgidl-serialization";
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;

function arg(name, fallback) {
  const i = process.argv.indexOf(`--${name}`);
  return i >= 0 && i + 1 < process.argv.length ? process.argv[i + 1] : fallback;
}

const url = arg("url");
const mode = arg("mode", "watch");
const out = arg("out");
const seconds = Number(arg("seconds", "5"));
const origin = arg("origin");
const clientCert = arg("cert");
const clientKey = arg("key");
const tlsIdentity = clientCert && clientKey ? { cert: readFileSync(clientCert), key: readFileSync(clientKey) } : {};
if (!url || !out) {
  process.stderr.write("usage: node ws_client.mjs --url URL --mode MODE --out FILE [options]\n");
  process.exit(2);
}

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
const wallNs = () => BigInt(Math.round((performance.timeOrigin + performance.now()) * 1e6));

function toJson(value) {
  if (typeof value === "bigint") return value.toString();
  if (ArrayBuffer.isView(value)) return Array.from(value, toJson);
  if (Array.isArray(value)) return value.map(toJson);
  if (value !== null && typeof value === "object") {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, toJson(v)]));
  }
  return value;
}

// One connection: serverInfo, channels by topic, decoders, statuses.
function connect() {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL],
                             { rejectUnauthorized: false, ...tlsIdentity, ...(origin ? { origin } : {}) });
    const client = new FoxgloveClient({ ws });
    const c = { ws, client, serverInfo: null, channels: new Map(), byId: new Map(), statuses: [], unadvertised: [],
                closed: false, errors: [] };
    client.on("serverInfo", (info) => { c.serverInfo = info; });
    client.on("status", (s) => { c.statuses.push({ level: s.level, message: s.message }); });
    client.on("advertise", (channels) => {
      for (const ch of channels) {
        c.channels.set(ch.topic, ch);
        c.byId.set(ch.id, ch);
      }
    });
    client.on("unadvertise", (ids) => {
      for (const id of ids) {
        const ch = c.byId.get(id);
        if (ch) { c.unadvertised.push(ch.topic); c.channels.delete(ch.topic); c.byId.delete(id); }
      }
    });
    client.on("error", (e) => { c.errors.push(String(e?.message ?? e)); });
    client.on("close", () => { c.closed = true; });
    client.on("open", () => resolve(c));
    ws.on("error", (e) => reject(e));
  });
}

async function waitFor(predicate, ms) {
  const end = Date.now() + ms;
  while (!predicate()) {
    if (Date.now() > end) return false;
    await sleep(10);
  }
  return true;
}

const decoders = new Map();  // schemaName -> MessageReader
function decoderFor(channel) {
  let d = decoders.get(channel.schemaName);
  if (!d) {
    d = new MessageReader(channel.schemaName, parseIDL(channel.schema));
    decoders.set(channel.schemaName, d);
  }
  return d;
}

// Subscribes to topics; counts and decodes every message.
function watch(c, topics) {
  const stats = {};
  const bySub = new Map();
  for (const topic of topics) {
    const ch = c.channels.get(topic);
    stats[topic] = { advertised: !!ch, count: 0, decodeErrors: 0, firstMs: null, lastMs: null, last: null,
                     vehicles: {} };
    if (!ch) continue;
    bySub.set(c.client.subscribe(ch.id), { topic, ch });
  }
  c.client.on("message", (m) => {
    const entry = bySub.get(m.subscriptionId);
    if (!entry) return;
    const s = stats[entry.topic];
    const now = Date.now();
    try {
      const bytes = new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength);
      s.last = decoderFor(entry.ch).readMessage(bytes);
      s.count += 1;
      // Keyed topics: messages per vehicle_id (every vehicle's instance is served).
      if (typeof s.last.vehicle_id === "string") {
        s.vehicles[s.last.vehicle_id] = (s.vehicles[s.last.vehicle_id] ?? 0) + 1;
      }
      s.firstMs ??= now;
      s.lastMs = now;
      s.lastReceiveTimestamp = m.timestamp;
    } catch (e) {
      s.decodeErrors += 1;
      s.decodeError = String(e.message);
    }
  });
  return stats;
}

function summarize(stats, windowS) {
  const result = {};
  for (const [topic, s] of Object.entries(stats)) {
    result[topic] = { advertised: s.advertised, count: s.count, decodeErrors: s.decodeErrors,
                      decodeError: s.decodeError, rateHz: s.count / windowS, vehicles: s.vehicles };
    if (topic === "rt/rover/state" && s.last) {
      result[topic].last = { seq: s.last.seq, command_source: s.last.command_source,
                             measured_vx: s.last.measured_twist.linear_mps.x,
                             position_x: s.last.position_w_m.x, mode: s.last.mode };
    } else if (s.last) {
      result[topic].sample = toJson(topic.endsWith("scene/update")
        ? { entities: s.last.entities.map((e) => ({ id: e.id, frame_id: e.frame_id, spheres: e.spheres.length,
                                                    lines: e.lines.length, cylinders: e.cylinders.length,
                                                    arrows: e.arrows.length })) }
        : topic.endsWith("scene/transforms")
          ? { frames: s.last.transforms.map((t) => `${t.parent_frame_id}->${t.child_frame_id}`) }
          : {});
    }
  }
  return result;
}

function base(c) {
  return { serverInfo: c.serverInfo, topics: [...c.channels.keys()].sort(), statuses: c.statuses,
           unadvertised: c.unadvertised, closed: c.closed, errors: c.errors };
}

async function modeWatch() {
  const c = await connect();
  await waitFor(() => c.serverInfo && c.channels.size > 0, 5000);
  const wantAll = arg("wait-topics", "");
  if (wantAll) await waitFor(() => wantAll.split(",").every((t) => c.channels.has(t)), 10000);
  const topics = arg("topics", "rt/rover/state").split(",");
  const stats = watch(c, topics);
  const stallAfter = Number(arg("stall-after", "-1"));
  const stallFor = Number(arg("stall-for", "0"));
  const started = Date.now();
  let stalledCount = null;
  if (stallAfter >= 0) {
    await sleep(stallAfter * 1000);
    c.ws._socket.pause();  // stop reading: the server's send buffer for us fills up
    await sleep(stallFor * 1000);
    c.ws._socket.resume();
    stalledCount = stats[topics[0]].count;
  }
  const remaining = seconds * 1000 - (Date.now() - started);
  if (remaining > 0) await sleep(remaining);
  const windowS = (Date.now() - started) / 1000;
  const result = { ...base(c), mode, windowS, stalledCount, stats: summarize(stats, windowS) };
  // Per-second state counts, to show "no interruption" rather than an average.
  c.client.close();
  return result;
}

async function modeWatchTimeline() {
  // watch, plus the state count in each 1 s bucket
  const c = await connect();
  await waitFor(() => c.serverInfo && c.channels.has("rt/rover/state"), 10000);
  const stats = watch(c, ["rt/rover/state"]);
  const buckets = [];
  let prev = 0;
  for (let i = 0; i < Math.round(seconds); ++i) {
    await sleep(1000);
    const n = stats["rt/rover/state"].count;
    buckets.push(n - prev);
    prev = n;
  }
  const result = { ...base(c), mode, buckets, stats: summarize(stats, seconds) };
  c.client.close();
  return result;
}

async function modePublish() {
  const c = await connect();
  await waitFor(() => c.serverInfo && c.channels.has("rt/rover/state"), 10000);
  const topic = arg("publish-topic", "rt/cmd_vel");
  const encoding = arg("encoding", "json");
  const vx = Number(arg("vx", "0.3"));
  const stats = watch(c, ["rt/rover/state"]);
  await sleep(500);
  const before = stats["rt/rover/state"].last;
  const statusesBefore = c.statuses.length;
  const channelId = c.client.advertise({ topic, encoding, schemaName: "geometry_msgs/msg/Twist" });
  let writer = null;
  if (encoding === "cdr") {
    const twistCh = c.channels.get("rt/cmd_vel");
    writer = twistCh ? new MessageWriter(twistCh.schemaName, parseIDL(twistCh.schema), { kind: 0x01 }) : null;
  }
  const twist = { linear: { x: vx, y: 0, z: 0 }, angular: { x: 0, y: 0, z: 0 } };
  const end = Date.now() + seconds * 1000;
  let sent = 0;
  let maxMeasuredVx = -Infinity;
  const sources = new Set();
  while (Date.now() < end) {
    const data = writer ? writer.writeMessage(twist) : new TextEncoder().encode(JSON.stringify(twist));
    c.client.sendMessage(channelId, data);
    sent += 1;
    await sleep(50);
    const s = stats["rt/rover/state"].last;
    if (s) {
      maxMeasuredVx = Math.max(maxMeasuredVx, s.measured_twist.linear_mps.x);
      sources.add(s.command_source);
    }
  }
  // The state while the twists were still arriving (the vehicle's cmd_vel watchdog
  // stops it 0.25 s after the last one).
  const after = stats["rt/rover/state"].last;
  await sleep(300);
  const pick = (s) => s && { command_source: s.command_source, measured_vx: s.measured_twist.linear_mps.x,
                              position_x: s.position_w_m.x, last_command_seq: s.last_command_seq.toString() };
  const result = { ...base(c), mode, sent, before: pick(before), after: pick(after), maxMeasuredVx,
                   commandSources: [...sources],
                   newStatuses: c.statuses.slice(statusesBefore) };
  c.client.close();
  return result;
}

async function modeBad() {
  const c = await connect();
  await waitFor(() => c.serverInfo && c.channels.has("rt/rover/state"), 10000);
  const state = c.channels.get("rt/rover/state");
  const publishTopic = arg("publish-topic", "rt/cmd_vel");
  const clientChannel = 77;
  const enc = (s) => new TextEncoder().encode(s);
  const frame = (channelId, payload) => {
    const buf = new Uint8Array(5 + payload.length);
    new DataView(buf.buffer).setUint8(0, 1);
    new DataView(buf.buffer).setUint32(1, channelId, true);
    buf.set(payload, 5);
    return buf;
  };
  const cases = [
    ["invalid JSON", () => c.ws.send("{not json")],
    ["unknown op", () => c.ws.send(JSON.stringify({ op: "frobnicate" }))],
    ["missing op", () => c.ws.send(JSON.stringify({ subscriptions: [] }))],
    ["wrong fields in subscribe", () => c.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: "a" }] }))],
    ["unknown channel", () => c.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 900, channelId: 424242 }] }))],
    ["unknown subscription", () => c.ws.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [31337] }))],
    ["binary garbage", () => c.ws.send(Uint8Array.from([0xde, 0xad, 0xbe, 0xef, 0x00, 0x01]))],
    ["short binary", () => c.ws.send(Uint8Array.from([0x01, 0x02]))],
    ["oversized frame", () => c.ws.send(new Uint8Array(200 * 1024).fill(0x01))],
    ["message on unknown client channel", () => c.ws.send(frame(4040, enc("{}")))],
    ["advertise a forbidden topic", () => c.ws.send(JSON.stringify({ op: "advertise",
      channels: [{ id: 5, topic: "rt/rover/state", encoding: "json", schemaName: "x" }] }))],
    ["advertise the allowed topic", () => c.ws.send(JSON.stringify({ op: "advertise",
      channels: [{ id: clientChannel, topic: publishTopic, encoding: "json", schemaName: "geometry_msgs/msg/Twist" }] }))],
    ["publish invalid JSON", () => c.ws.send(frame(clientChannel, enc("{\"linear\":")))],
    ["publish wrong fields", () => c.ws.send(frame(clientChannel, enc(JSON.stringify({ speed: 3 }))))],
    ["publish wrong types", () => c.ws.send(frame(clientChannel, enc(JSON.stringify({ linear: { x: "fast" } }))))],
    ["publish NaN", () => c.ws.send(frame(clientChannel, enc("{\"linear\":{\"x\":NaN}}")))],
    ["publish infinity", () => c.ws.send(frame(clientChannel, enc("{\"linear\":{\"x\":1e999}}")))],
    ["publish binary garbage", () => c.ws.send(frame(clientChannel, Uint8Array.from([0xff, 0xfe, 0x00, 0x07])))],
    ["unsupported op", () => c.ws.send(JSON.stringify({ op: "getParameters", parameterNames: [] }))],
  ];
  const results = [];
  for (const [name, send] of cases) {
    const n = c.statuses.length;
    send();
    await waitFor(() => c.statuses.length > n, 2000);
    results.push({ name, statuses: c.statuses.slice(n).map((s) => s.message) });
    await sleep(50);
  }
  // Still served after all that: a few state messages must decode.
  const stats = watch(c, ["rt/rover/state"]);
  await sleep(1000);
  const result = { ...base(c), mode, cases: results, stats: summarize(stats, 1.0), stateChannel: state?.id };
  c.client.close();
  return result;
}

async function modeBench() {
  const n = Number(arg("connections", "1"));
  const clients = [];
  for (let i = 0; i < n; ++i) clients.push(await connect());
  await Promise.all(clients.map((c) => waitFor(() => c.channels.has("rt/rover/state"), 10000)));
  const latencies = [];
  let decodeErrors = 0;
  let warm = true;
  for (const c of clients) {
    const ch = c.channels.get("rt/rover/state");
    const sub = c.client.subscribe(ch.id);
    const reader = decoderFor(ch);
    c.client.on("message", (m) => {
      if (m.subscriptionId !== sub) return;
      const now = wallNs();
      try {
        const s = reader.readMessage(new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength));
        if (!warm) latencies.push(Number(now - BigInt(s.stamp_ns)) / 1000.0);  // [us]
      } catch {
        decodeErrors += 1;
      }
    });
  }
  await sleep(1000);
  warm = false;
  await sleep(seconds * 1000);
  for (const c of clients) c.client.close();
  latencies.sort((a, b) => a - b);
  const q = (p) => (latencies.length ? latencies[Math.min(latencies.length - 1, Math.floor(p * latencies.length))] : null);
  return { mode, connections: n, samples: latencies.length, decodeErrors, p50_us: q(0.5), p99_us: q(0.99),
           max_us: latencies.length ? latencies[latencies.length - 1] : null };
}

const modes = { watch: modeWatch, timeline: modeWatchTimeline, publish: modePublish, bad: modeBad, bench: modeBench };
if (!modes[mode]) {
  process.stderr.write(`unknown mode ${mode}\n`);
  process.exit(2);
}
try {
  const result = await modes[mode]();
  writeFileSync(out, JSON.stringify(toJson(result), null, 1));
  process.exit(0);
} catch (e) {
  writeFileSync(out, JSON.stringify({ mode, failure: String(e?.stack ?? e) }));
  process.stderr.write(`ws_client: ${e?.stack ?? e}\n`);
  process.exit(1);
}
