// The live view seen by a client nobody here wrote (ctest FoxgloveNodeClient.SeesTheFlightLive):
// @foxglove/ws-protocol's FoxgloveClient over the `ws` package connects to `aerobat foxglove`,
// subscribes to every advertised channel, and a short lockstep flight with DDS (and the camera
// topic) on is flown meanwhile. Every message must parse as JSON and validate against its
// channel's advertised JSON Schema (Ajv); the pose, trajectory, map and image channels must
// carry messages, with the frames and encodings Foxglove expects. Counts have margins; nothing
// is timed. Exit 0 on success, 1 with the reasons on failure.
//
//   node foxglove_client.mjs --aerobat BIN --mission MISSION.yaml --domain N
import { spawn } from "node:child_process";
import net from "node:net";
import process from "node:process";

import wsProtocol from "@foxglove/ws-protocol";
import AjvModule from "ajv";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const Ajv = AjvModule.default ?? AjvModule;

function argOf(name) {
  const i = process.argv.indexOf(name);
  if (i < 0 || i + 1 >= process.argv.length) throw new Error(`missing ${name}`);
  return process.argv[i + 1];
}
const aerobat = argOf("--aerobat");
const mission = argOf("--mission");
const domain = argOf("--domain");

const failures = [];
function check(ok, what) {
  if (!ok) failures.push(what);
}

function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.once("error", reject);
    s.listen(0, "127.0.0.1", () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

function run(cmd, args, name) {
  const child = spawn(cmd, args, { stdio: ["ignore", "pipe", "pipe"] });
  let out = "";
  child.stdout.on("data", (d) => (out += d));
  child.stderr.on("data", (d) => (out += d));
  const done = new Promise((resolve) => child.on("exit", (code, signal) => resolve({ code, signal, out })));
  return { child, done, name, output: () => out };
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/// Connects, retrying while the server is still starting (a bounded number of attempts).
/// `setup(client)` attaches the handlers before the connection opens: the server's first
/// messages may be read in the same tick as the handshake.
async function connect(url, setup) {
  for (let attempt = 0; attempt < 100; ++attempt) {
    const client = await new Promise((resolve) => {
      const c = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
      const onError = () => resolve(null);
      c.on("error", onError);
      c.on("open", () => {
        c.off("error", onError);
        resolve(c);
      });
      setup(c);
    });
    if (client) return client;
    await sleep(100);
  }
  throw new Error(`could not connect to ${url}`);
}

const port = await freePort();
const bridge = run(aerobat, ["foxglove", "--domain", domain, "--port", String(port), "--duration", "600"], "foxglove");
let flight = null;
try {
  const ajv = new Ajv({ allErrors: true, strict: false });
  const channels = new Map(); // channel id -> {topic, schemaName, validate}
  const bySub = new Map(); // subscription id -> channel id
  const counts = new Map(); // topic -> messages
  const samples = new Map(); // topic -> last parsed message
  const invalid = [];
  let serverInfo = null;
  let lastArrival = 0; // message count at the last check
  let received = 0;
  const errors = [];
  let advertisedNow;
  const advertised = new Promise((resolve) => (advertisedNow = resolve));
  const setup = (client) => {
    client.on("advertise", (list) => {
      for (const ch of list) {
        let validate = null;
        try {
          validate = ajv.compile(JSON.parse(ch.schema));
        } catch (e) {
          invalid.push(`${ch.topic}: schema does not compile: ${e.message}`);
        }
        check(ch.encoding === "json", `${ch.topic}: encoding ${ch.encoding}`);
        check(ch.schemaEncoding === "jsonschema", `${ch.topic}: schemaEncoding ${ch.schemaEncoding}`);
        channels.set(ch.id, { topic: ch.topic, schemaName: ch.schemaName, validate });
        counts.set(ch.topic, 0);
        bySub.set(client.subscribe(ch.id), ch.id);
      }
      advertisedNow();
    });
    client.on("message", ({ subscriptionId, data }) => {
      ++received;
      const ch = channels.get(bySub.get(subscriptionId));
      if (!ch) {
        invalid.push(`a message for unknown subscription ${subscriptionId}`);
        return;
      }
      counts.set(ch.topic, counts.get(ch.topic) + 1);
      let msg;
      try {
        msg = JSON.parse(new TextDecoder().decode(data));
      } catch (e) {
        invalid.push(`${ch.topic}: not JSON (${e.message})`);
        return;
      }
      if (ch.validate && !ch.validate(msg)) {
        invalid.push(`${ch.topic}: ${ajv.errorsText(ch.validate.errors)}`);
      }
      samples.set(ch.topic, msg);
      if (ch.topic === "/tf") {
        const key = `${msg.parent_frame_id}->${msg.child_frame_id}`;
        counts.set(key, (counts.get(key) ?? 0) + 1);
      }
    });
    client.on("serverInfo", (info) => (serverInfo = info));
  };
  const client = await connect(`ws://127.0.0.1:${port}`, setup);
  client.on("error", (e) => errors.push(String(e)));
  await advertised;
  // Subscribed to everything: now fly (DDS on, the camera topic on, a short lockstep flight).
  flight = run(
    aerobat,
    ["run", mission, "--clock", "lockstep", "--quiet", "--seed", "1", "--set", `dds.domain=${domain}`,
     "--set", "dds.camera=true", "--set", "time_limit_s=4"],
    "run",
  );
  const flown = await flight.done;
  check(flown.code === 0, `aerobat run exited ${flown.code} (${flown.signal ?? "no signal"}):\n${flown.out}`);
  // Let the bridge forward what it still holds: wait until a few checks in a row see nothing new.
  for (let quiet = 0; quiet < 5; ) {
    await sleep(300);
    quiet = received === lastArrival ? quiet + 1 : 0;
    lastArrival = received;
  }
  client.close();

  check(serverInfo !== null && serverInfo.name === "aerobat", `serverInfo: ${JSON.stringify(serverInfo)}`);
  check(channels.size >= 8, `only ${channels.size} channels advertised`);
  check(errors.length === 0, `client errors: ${errors.join("; ")}`);
  check(invalid.length === 0, `invalid messages (${invalid.length}), first: ${invalid.slice(0, 5).join(" | ")}`);
  // Margins: a 4 s flight has 100 truth and estimate messages each (100 Hz state decimated to
  // 25 Hz by the bridge), 20 plans, 40 camera frames.
  const atLeast = {
    "/aerobat/state/truth/pose": 50,
    "/aerobat/state/estimate/pose": 50,
    "/aerobat/state/estimate/covariance": 50,
    "world->base_link": 50,
    "base_link->camera_left": 50,
    "/aerobat/trajectory": 2,
    "/aerobat/smoothed_path": 2,
    "/aerobat/map": 1,
    "/aerobat/frontiers": 1,
    "/aerobat/camera/left": 2,
    "/aerobat/task_stats": 1,
    "/aerobat/events": 1,
  };
  for (const [topic, n] of Object.entries(atLeast)) {
    check((counts.get(topic) ?? 0) >= n, `${topic}: ${counts.get(topic) ?? 0} messages (expected at least ${n})`);
  }
  const pose = samples.get("/aerobat/state/estimate/pose");
  check(pose?.frame_id === "world", `estimate pose frame ${pose?.frame_id}`);
  const image = samples.get("/aerobat/camera/left");
  if (image) {
    const jpeg = Buffer.from(image.data, "base64");
    check(image.format === "jpeg" && jpeg[0] === 0xff && jpeg[1] === 0xd8, "camera: not a JPEG");
    check(image.frame_id === "camera_left", `camera frame ${image.frame_id}`);
  }
  const grid = samples.get("/aerobat/map");
  if (grid) {
    const cells = Buffer.from(grid.data, "base64").length;
    check(grid.frame_id === "world" && grid.column_count > 0 && cells % grid.column_count === 0 && cells > 0,
          `map grid: ${grid.column_count} columns, ${cells} bytes, frame ${grid.frame_id}`);
  }
  const plan = samples.get("/aerobat/trajectory");
  check((plan?.entities?.[0]?.lines?.[0]?.points?.length ?? 0) >= 2, "trajectory: no line of at least 2 points");

  for (const [topic, n] of [...counts.entries()].sort()) console.log(`  ${topic}: ${n}`);
} catch (e) {
  failures.push(`error: ${e.stack ?? e}`);
} finally {
  if (flight) flight.child.kill("SIGTERM");
  bridge.child.kill("SIGTERM");
}
const stopped = await bridge.done;
check(stopped.code === 0, `aerobat foxglove exited ${stopped.code} (${stopped.signal ?? "no signal"}) after SIGTERM`);
check(/frames sent to 1 client/.test(stopped.out), `aerobat foxglove's summary: ${stopped.out}`);
console.log(stopped.out.trim());
if (failures.length > 0) {
  console.error(`FAILED:\n- ${failures.join("\n- ")}`);
  process.exit(1);
}
console.log("ok: every advertised channel validated against its schema");
