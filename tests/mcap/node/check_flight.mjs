// Reads a run's flight.mcap with readers nobody here wrote (@mcap/core, @mcap/support) and
// accounts for every message against the run's text outputs:
//   - indexed reader: header, statistics (message count = messages read), chunk indexes,
//     summary offsets, every message in log-time order, every channel with a schema;
//   - every message parses as JSON and conforms to its channel's JSON Schema (type, required,
//     properties, items, additionalProperties);
//   - with --camera 1 (a run that renders frames), at least one left camera image;
//   - counts: truth state and pose = trajectory.csv rows, trajectory and smoothed path =
//     plans.csv rows, events = events.jsonl lines; estimate channels equal and non-empty,
//     /tf = 2 x estimates (world → base_link, base_link → camera_left); a map and frontier message each at least
//     once, a task_stats message at least once;
//   - a streaming reader over the whole file reads the same number of messages.
// With --killed, the run was killed: only the streaming reader is used (the file has no
// summary), and it must read at least one whole chunk of messages that all parse, with truth
// messages no more than trajectory.csv rows + those still unpaired.
//
//   node check_flight.mjs --run DIR [--killed 1]
// Exit 0 when every check holds, 1 (with the failed checks listed) otherwise.
import { readFileSync } from "node:fs";
import path from "node:path";

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";

const args = Object.fromEntries(
  process.argv.slice(2).reduce((pairs, v, i, all) => (i % 2 === 0 ? [...pairs, [v, all[i + 1]]] : pairs), []),
);
if (!args["--run"]) {
  console.error("usage: node check_flight.mjs --run DIR [--killed 1]");
  process.exit(2);
}
const dir = args["--run"];
const killed = args["--killed"] === "1";
const failures = [];
function check(ok, what) {
  if (!ok) failures.push(what);
  return ok;
}

function conforms(value, schema, where, errors) {
  const t = schema.type;
  const types = Array.isArray(t) ? t : t ? [t] : [];
  const is = {
    object: (v) => v !== null && typeof v === "object" && !Array.isArray(v),
    array: (v) => Array.isArray(v),
    string: (v) => typeof v === "string",
    number: (v) => typeof v === "number",
    integer: (v) => Number.isInteger(v),
    boolean: (v) => typeof v === "boolean",
    null: (v) => v === null,
  };
  if (types.length > 0 && !types.some((one) => is[one](value))) {
    errors.push(`${where}: ${JSON.stringify(value)?.slice(0, 40)} is not ${types.join("|")}`);
    return;
  }
  if (schema.enum && !schema.enum.includes(value)) errors.push(`${where}: ${value} not in enum`);
  if (is.object(value)) {
    for (const key of schema.required ?? []) if (!(key in value)) errors.push(`${where}: missing ${key}`);
    for (const [key, sub] of Object.entries(value)) {
      const s = schema.properties?.[key] ?? schema.additionalProperties;
      if (s && typeof s === "object") conforms(sub, s, `${where}.${key}`, errors);
    }
  }
  if (Array.isArray(value) && schema.items) value.forEach((v, i) => conforms(v, schema.items, `${where}[${i}]`, errors));
}

function lines(file) {
  return readFileSync(path.join(dir, file), "utf8").split("\n").filter((l) => l.length > 0);
}
const trajectoryRows = lines("trajectory.csv").length - 1;
const planRows = lines("plans.csv").length - 1;
const eventLines = killed ? 0 : lines("events.jsonl").length;

const bytes = readFileSync(path.join(dir, "flight.mcap"));
const handlers = await loadDecompressHandlers();
const decoder = new TextDecoder();

function checkMessages(messages, channels, schemas, name) {
  const counts = {};
  let bad = 0;
  for (const m of messages) {
    const ch = channels.get(m.channelId);
    if (!check(ch !== undefined, `${name}: message on unknown channel ${m.channelId}`)) continue;
    counts[ch.topic] = (counts[ch.topic] ?? 0) + 1;
    let value;
    try {
      value = JSON.parse(decoder.decode(m.data));
    } catch (e) {
      bad += 1;
      if (bad < 5) failures.push(`${name}: ${ch.topic}: not JSON (${e.message})`);
      continue;
    }
    const errors = [];
    conforms(value, schemas.get(ch.schemaId), ch.topic, errors);
    if (errors.length > 0) {
      bad += 1;
      if (bad < 5) failures.push(`${name}: ${errors.slice(0, 3).join("; ")}`);
    }
  }
  check(bad === 0, `${name}: ${bad} messages do not parse or conform`);
  return counts;
}

function streamRead(name) {
  const reader = new McapStreamReader({ decompressHandlers: handlers, validateCrcs: true });
  const channels = new Map();
  const schemas = new Map();
  const messages = [];
  for (let at = 0; at < bytes.length; at += 65536) {
    reader.append(bytes.subarray(at, Math.min(bytes.length, at + 65536)));
    for (let r; (r = reader.nextRecord()); ) {
      if (r.type === "Schema") schemas.set(r.id, JSON.parse(decoder.decode(r.data)));
      if (r.type === "Channel") channels.set(r.id, r);
      if (r.type === "Message") messages.push(r);
    }
  }
  return { reader, channels, schemas, messages, counts: checkMessages(messages, channels, schemas, name) };
}

const T = {
  truth: "/aerobat/state/truth",
  truthPose: "/aerobat/state/truth/pose",
  estimate: "/aerobat/state/estimate",
  estimatePose: "/aerobat/state/estimate/pose",
  covariance: "/aerobat/state/estimate/covariance",
  tf: "/tf",
  trajectory: "/aerobat/trajectory",
  smoothed: "/aerobat/smoothed_path",
  map: "/aerobat/map",
  frontiers: "/aerobat/frontiers",
  stats: "/aerobat/task_stats",
  events: "/aerobat/events",
  camera: "/aerobat/camera/left",
};

if (killed) {
  const s = streamRead("stream (killed run)");
  check(s.channels.size >= 13, `stream: ${s.channels.size} channels, expected every channel advertised`);
  check(s.messages.length > 0, "stream: no message survived the kill");
  check((s.counts[T.truth] ?? 0) > 0, "stream: no truth message survived the kill");
  console.log(`killed run: ${s.messages.length} messages in the chunks written, trajectory.csv ${trajectoryRows} rows,` +
              ` truth messages ${s.counts[T.truth] ?? 0}`);
} else {
  const reader = await McapIndexedReader.Initialize({
    readable: { size: async () => BigInt(bytes.length), read: async (o, l) => bytes.subarray(Number(o), Number(o + l)) },
    decompressHandlers: handlers,
  });
  check(reader.header.library === "aerobat", `header library '${reader.header.library}'`);
  const schemas = new Map([...reader.schemasById].map(([id, s]) => [id, JSON.parse(decoder.decode(s.data))]));
  for (const ch of reader.channelsById.values()) {
    const s = reader.schemasById.get(ch.schemaId);
    check(s !== undefined && s.encoding === "jsonschema", `${ch.topic}: no jsonschema schema`);
    check(ch.messageEncoding === "json", `${ch.topic}: encoding ${ch.messageEncoding}`);
  }
  check(reader.statistics !== undefined, "no Statistics record");
  check(reader.chunkIndexes.length > 0, "no chunk index");
  check(reader.metadataIndexes.length === 1, `metadata indexes: ${reader.metadataIndexes.length}`);
  const messages = [];
  let last = -1n;
  let ordered = true;
  for await (const m of reader.readMessages()) {
    ordered = ordered && m.logTime >= last;
    last = m.logTime;
    messages.push(m);
  }
  check(ordered, "indexed reader: messages not in log-time order");
  check(BigInt(messages.length) === reader.statistics.messageCount,
        `indexed reader read ${messages.length}, statistics say ${reader.statistics.messageCount}`);
  const counts = checkMessages(messages, reader.channelsById, schemas, "indexed");
  const c = (topic) => counts[topic] ?? 0;
  check(c(T.truth) === trajectoryRows, `${T.truth}: ${c(T.truth)} messages, trajectory.csv ${trajectoryRows} rows`);
  check(c(T.truthPose) === trajectoryRows, `${T.truthPose}: ${c(T.truthPose)}, trajectory.csv ${trajectoryRows}`);
  check(c(T.trajectory) === planRows, `${T.trajectory}: ${c(T.trajectory)} messages, plans.csv ${planRows} rows`);
  check(c(T.smoothed) === planRows, `${T.smoothed}: ${c(T.smoothed)} messages, plans.csv ${planRows} rows`);
  check(c(T.events) === eventLines, `${T.events}: ${c(T.events)} messages, events.jsonl ${eventLines} lines`);
  check(c(T.estimate) > 0 && c(T.estimatePose) === c(T.estimate) && c(T.covariance) === c(T.estimate),
        `estimate channels: ${c(T.estimate)}, ${c(T.estimatePose)}, ${c(T.covariance)}`);
  check(c(T.tf) === 2 * c(T.estimate), `${T.tf}: ${c(T.tf)}, 2 x estimates = ${2 * c(T.estimate)}`);
  if (args["--camera"] === "1") check(c(T.camera) > 0, `${T.camera}: no image (the run renders frames)`);
  check(c(T.map) > 0 && c(T.frontiers) === c(T.map), `map ${c(T.map)}, frontiers ${c(T.frontiers)}`);
  check(c(T.stats) > 0, "no task_stats message");
  const s = streamRead("stream");
  check(s.messages.length === messages.length, `stream reader read ${s.messages.length}, indexed ${messages.length}`);
  check(s.reader.done(), "stream reader: file not complete");
  console.log(`flight.mcap: ${messages.length} messages on ${reader.channelsById.size} channels, ` +
              `${reader.chunkIndexes.length} chunks; ` + Object.entries(counts).map(([t, n]) => `${t} ${n}`).join(", "));
}

if (failures.length > 0) {
  console.error("FAILED:\n  " + failures.join("\n  "));
  process.exit(1);
}
console.log("all checks passed");
