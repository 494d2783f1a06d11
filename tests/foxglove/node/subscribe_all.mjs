// A Foxglove client for measurements (scripts/live_view_cost.sh): connects to URL, subscribes to
// every advertised channel, and on SIGTERM/SIGINT prints the messages and bytes it received per
// topic as one JSON line. The test client is foxglove_client.mjs.
//
//   node subscribe_all.mjs ws://127.0.0.1:8765
import process from "node:process";

import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const url = process.argv[2];
const topics = new Map();
const counts = {};
function start(attempt) {
  const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const bySub = new Map();
  client.on("advertise", (list) => {
    for (const ch of list) {
      topics.set(ch.id, ch.topic);
      counts[ch.topic] ??= { messages: 0, bytes: 0 };
      bySub.set(client.subscribe(ch.id), ch.topic);
    }
  });
  client.on("message", ({ subscriptionId, data }) => {
    const c = counts[bySub.get(subscriptionId)];
    c.messages += 1;
    c.bytes += data.byteLength;
  });
  client.on("error", () => {
    if (attempt < 100) setTimeout(() => start(attempt + 1), 100);
  });
}
start(0);
const stop = () => {
  console.log(JSON.stringify(counts));
  process.exit(0);
};
process.on("SIGTERM", stop);
process.on("SIGINT", stop);
