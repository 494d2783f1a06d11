// Reads MCAP files written by aerobat::mcap (through write_mcap_fixture) with readers nobody
// here wrote: @mcap/core's McapIndexedReader (summary, statistics, chunk and message indexes,
// every message in log-time order) and McapStreamReader on copies cut mid-file (every message
// of the whole chunks before the cut, no error). Decompression: @mcap/support.
//
//   node read_mcap.mjs --writer PATH_TO_write_mcap_fixture --dir SCRATCH_DIR
// Exit 0 when every check holds, 1 (with the failed checks listed) otherwise.
import { execFileSync } from "node:child_process";
import { readFileSync, writeFileSync } from "node:fs";
import path from "node:path";
import zlib from "node:zlib";

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";

const args = Object.fromEntries(
  process.argv.slice(2).reduce((pairs, v, i, all) => (i % 2 === 0 ? [...pairs, [v, all[i + 1]]] : pairs), []),
);
if (!args["--writer"] || !args["--dir"]) {
  console.error("usage: node read_mcap.mjs --writer PATH --dir DIR");
  process.exit(2);
}

const failures = [];
function check(ok, what) {
  if (!ok) failures.push(what);
  return ok;
}

// Message counts per topic, chosen here (the reader side), passed to the writer.
const COUNTS = {
  "/aerobat/pose": 1200,
  "/aerobat/events": 150,
  "/aerobat/stats/control": 600,
  "/aerobat/raw": 50,
};
const TOTAL = Object.values(COUNTS).reduce((a, b) => a + b, 0);
const SCHEMAS = {
  "/aerobat/pose": "foxglove.PoseInFrame",
  "/aerobat/events": "foxglove.Log",
  "/aerobat/stats/control": "aerobat.TaskStats",
  "/aerobat/raw": undefined,
};

// A small JSON Schema check: type, required and properties, recursively.
function conforms(value, schema) {
  const types = { object: "object", string: "string", number: "number", integer: "number" };
  if (schema.type && typeof value !== types[schema.type]) return false;
  if (schema.type === "integer" && !Number.isInteger(value)) return false;
  for (const key of schema.required ?? []) if (!(key in value)) return false;
  for (const [key, sub] of Object.entries(schema.properties ?? {})) {
    if (key in value && !conforms(value[key], sub)) return false;
  }
  return true;
}

// node:zlib has crc32 from Node 20.15; before that, @foxglove/crc (installed with @mcap/core).
const crc32 =
  typeof zlib.crc32 === "function" ? (bytes) => zlib.crc32(bytes) >>> 0 : (await import("@foxglove/crc")).crc32;

function readableOf(bytes) {
  return {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
}

async function checkIndexed(name, bytes, handlers, compression) {
  const reader = await McapIndexedReader.Initialize({ readable: readableOf(bytes), decompressHandlers: handlers });
  check(reader.header.library === "aerobat", `${name}: header library '${reader.header.library}'`);
  const stats = reader.statistics;
  if (!check(stats !== undefined, `${name}: no Statistics record`)) return [];
  check(stats.messageCount === BigInt(TOTAL), `${name}: statistics messageCount ${stats.messageCount} != ${TOTAL}`);
  check(stats.chunkCount === reader.chunkIndexes.length, `${name}: chunkCount ${stats.chunkCount} vs chunk indexes`);
  check(reader.chunkIndexes.length > 4, `${name}: only ${reader.chunkIndexes.length} chunks`);
  check(stats.metadataCount === 1 && reader.metadataIndexes.length === 1, `${name}: metadata count`);
  for (const opcode of [0x03, 0x04, 0x08, 0x0b, 0x0d]) {
    check(reader.summaryOffsetsByOpcode.has(opcode), `${name}: no summary offset for opcode ${opcode}`);
  }
  check(
    reader.dataSectionCrc === crc32(bytes.subarray(0, Number(reader.dataEndOffset))),
    `${name}: data section CRC ${reader.dataSectionCrc} is not the CRC-32 of the ${reader.dataEndOffset} bytes before Data End`,
  );
  const topicOf = new Map();
  for (const [id, channel] of reader.channelsById) {
    topicOf.set(id, channel.topic);
    check(channel.messageEncoding === "json", `${name}: ${channel.topic} encoding ${channel.messageEncoding}`);
    const count = stats.channelMessageCounts.get(id);
    check(count === BigInt(COUNTS[channel.topic]), `${name}: ${channel.topic} statistics count ${count}`);
    const schema = reader.schemasById.get(channel.schemaId);
    check(schema?.name === SCHEMAS[channel.topic], `${name}: ${channel.topic} schema ${schema?.name}`);
    if (schema) check(schema.encoding === "jsonschema", `${name}: ${schema.name} encoding ${schema.encoding}`);
  }
  check(topicOf.size === 4, `${name}: ${topicOf.size} channels`);
  let previousEnd = -1n;
  for (const ci of reader.chunkIndexes) {
    check(ci.compression === compression, `${name}: chunk at ${ci.chunkStartOffset} compression '${ci.compression}'`);
    check(ci.messageIndexOffsets.size > 0, `${name}: chunk at ${ci.chunkStartOffset} has no message indexes`);
    check(ci.messageStartTime > previousEnd, `${name}: chunk time ranges overlap`);
    previousEnd = ci.messageEndTime;
  }
  for await (const metadata of reader.readMetadata()) {
    check(metadata.name === "fixture" && metadata.metadata.get("writer") === "write_mcap_fixture", `${name}: metadata`);
  }
  return await checkMessages(name, reader, topicOf);
}

async function checkMessages(name, reader, topicOf) {
  const all = [];
  const next = new Map();
  let lastTime = 0n;
  for await (const m of reader.readMessages()) {
    const topic = topicOf.get(m.channelId);
    check(m.logTime >= lastTime, `${name}: message ${all.length} out of log-time order`);
    lastTime = m.logTime;
    const expected = next.get(topic) ?? 0;
    check(m.sequence === expected, `${name}: ${topic} sequence ${m.sequence}, expected ${expected}`);
    next.set(topic, expected + 1);
    const value = JSON.parse(new TextDecoder().decode(m.data));
    check(value.seq === m.sequence, `${name}: ${topic} payload seq ${value.seq} vs ${m.sequence}`);
    const schema = reader.schemasById.get(reader.channelsById.get(m.channelId).schemaId);
    if (schema) {
      check(conforms(value, JSON.parse(new TextDecoder().decode(schema.data))), `${name}: ${topic} #${m.sequence} schema`);
    }
    check(m.publishTime === m.logTime - 1000n, `${name}: publish time`);
    all.push(m);
  }
  check(all.length === TOTAL, `${name}: read ${all.length} of ${TOTAL} messages`);
  for (const [topic, n] of Object.entries(COUNTS)) check(next.get(topic) === n, `${name}: ${topic} read ${next.get(topic)}`);
  // Index-driven reads: one topic, a time window, reverse order.
  let events = 0;
  for await (const m of reader.readMessages({ topics: ["/aerobat/events"] })) events += topicOf.get(m.channelId) === "/aerobat/events";
  check(events === COUNTS["/aerobat/events"], `${name}: topic filter read ${events} events`);
  const [t0, t1] = [all[500].logTime, all[1500].logTime];
  let windowed = 0;
  for await (const m of reader.readMessages({ startTime: t0, endTime: t1 })) windowed += m.logTime >= t0 && m.logTime <= t1;
  check(windowed === 1001, `${name}: time window read ${windowed} of 1001`);
  let reversed = 0;
  let previous = BigInt(Number.MAX_SAFE_INTEGER) * 1000000000n;
  for await (const m of reader.readMessages({ reverse: true })) {
    check(m.logTime <= previous, `${name}: reverse read out of order`);
    previous = m.logTime;
    ++reversed;
  }
  check(reversed === TOTAL, `${name}: reverse read ${reversed}`);
  return all;
}

// Streams a copy cut at `cut` bytes, fed in 64 KiB pieces as a live reader would get it.
function streamCut(name, bytes, cut, handlers) {
  const reader = new McapStreamReader({ decompressHandlers: handlers, validateCrcs: true });
  const messages = [];
  try {
    for (let at = 0; at < cut; at += 65536) {
      reader.append(bytes.subarray(at, Math.min(cut, at + 65536)));
      for (let record; (record = reader.nextRecord()); ) if (record.type === "Message") messages.push(record);
    }
  } catch (e) {
    check(false, `${name}: stream reader threw before the cut at ${cut}: ${e.message}`);
  }
  check(!reader.done(), `${name}: stream reader claims a complete file cut at ${cut}`);
  return { messages, remaining: reader.bytesRemaining() };
}

async function checkTruncated(name, bytes, handlers, all) {
  const reader = await McapIndexedReader.Initialize({ readable: readableOf(bytes), decompressHandlers: handlers });
  const chunks = [...reader.chunkIndexes].sort((a, b) => Number(a.chunkStartOffset - b.chunkStartOffset));
  const k = Math.floor(chunks.length / 2);
  const c = chunks[k];
  const start = Number(c.chunkStartOffset);
  const end = Number(c.chunkStartOffset + c.chunkLength);
  // [cut, the last chunk whose messages the cut keeps]
  const cuts = [
    [start, chunks[k - 1]], // right after chunk k-1's message indexes
    [start + 5, chunks[k - 1]], // inside chunk k's record prefix
    [Math.floor((start + end) / 2), chunks[k - 1]], // mid chunk k
    [end + 3, c], // chunk k whole, its message indexes cut
  ];
  for (const [cut, lastWhole] of cuts) {
    const copy = path.join(args["--dir"], `${name}.cut${cut}.mcap`);
    writeFileSync(copy, bytes.subarray(0, cut));
    const { messages, remaining } = streamCut(`${name} cut ${cut}`, readFileSync(copy), cut, handlers);
    const expected = all.filter((m) => m.logTime <= lastWhole.messageEndTime);
    check(expected.length > 0, `${name}: nothing expected before cut ${cut}`);
    check(messages.length === expected.length, `${name}: cut ${cut} streamed ${messages.length} of ${expected.length}`);
    const same = messages.every(
      (m, i) =>
        m.channelId === expected[i].channelId &&
        m.sequence === expected[i].sequence &&
        m.logTime === expected[i].logTime &&
        Buffer.compare(Buffer.from(m.data), Buffer.from(expected[i].data)) === 0,
    );
    check(same, `${name}: cut ${cut} streamed messages differ from the indexed read`);
    check(cut === start || remaining > 0, `${name}: cut ${cut} left no partial record (${remaining} bytes)`);
    let indexedRefused = false;
    try {
      await McapIndexedReader.Initialize({ readable: readableOf(readFileSync(copy)), decompressHandlers: handlers });
    } catch {
      indexedRefused = true;
    }
    check(indexedRefused, `${name}: the indexed reader accepted a file cut at ${cut}`);
  }
}

async function main() {
  const handlers = await loadDecompressHandlers();
  for (const [compression, expected] of [["zstd", "zstd"], ["lz4", "lz4"], ["none", ""]]) {
    const file = path.join(args["--dir"], `fixture_${compression}.mcap`);
    const out = execFileSync(args["--writer"], [
      "--out", file, "--compression", compression, "--chunk-size", "32768", "--counts", Object.values(COUNTS).join(","),
    ]);
    process.stdout.write(out);
    const bytes = readFileSync(file);
    const before = failures.length;
    const all = await checkIndexed(compression, bytes, handlers, expected);
    if (all.length === TOTAL) await checkTruncated(compression, bytes, handlers, all);
    console.log(`${compression}: ${failures.length === before ? "ok" : "FAILED"} (${all.length} messages read)`);
  }
  if (failures.length > 0) {
    console.error(`${failures.length} check(s) failed:`);
    for (const f of failures.slice(0, 40)) console.error(`  ${f}`);
    process.exit(1);
  }
  console.log("every check passed");
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
