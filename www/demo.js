// The day-one page: the world steps in wasm (target evading, chasers at random) and is drawn
// here. Every offset into a frame comes from the schema exported by Rust.
import init, { Demo, schema } from '../pkg/maddpg_e.js';

const STEPS_PER_SECOND = 10; // dt = 0.1 s
const COLORS = { chaser: '#d04040', target: '#30a030', obstacle: '#333' };

function drawFrame(ctx, s, frame) {
  const { width, height } = ctx.canvas;
  const scale = width / 2; // the arena is [-1, 1]^2
  const at = (e, f) => frame[s.header.length + e * s.entity_fields.length + s.entity_fields.indexOf(f)];
  ctx.clearRect(0, 0, width, height);
  s.entity_kinds.forEach((kind, e) => {
    const x = (at(e, 'x') + 1) * scale;
    const y = (1 - at(e, 'y')) * scale;
    ctx.beginPath();
    ctx.arc(x, y, at(e, 'radius') * scale, 0, 2 * Math.PI);
    ctx.fillStyle = COLORS[kind];
    ctx.fill();
    if (kind !== 'obstacle') {
      const h = at(e, 'heading');
      ctx.beginPath();
      ctx.moveTo(x, y);
      ctx.lineTo(x + Math.cos(h) * at(e, 'radius') * scale * 1.6, y - Math.sin(h) * at(e, 'radius') * scale * 1.6);
      ctx.strokeStyle = '#000';
      ctx.stroke();
    }
  });
}

async function main() {
  await init();
  const s = JSON.parse(schema()).frame;
  const demo = new Demo('{}', 1);
  const ctx = document.getElementById('arena').getContext('2d');
  const ep = document.getElementById('episode');
  const st = document.getElementById('step');
  let last = performance.now();
  let frame = demo.step();
  function tick(now) {
    if (now - last >= 1000 / STEPS_PER_SECOND) {
      last = now;
      frame = demo.step();
      ep.textContent = String(frame[s.header.indexOf('episode')] - 1);
      st.textContent = String(frame[s.header.indexOf('step')]);
    }
    drawFrame(ctx, s, frame);
    requestAnimationFrame(tick);
  }
  requestAnimationFrame(tick);
}

main().catch((e) => {
  document.getElementById('error').textContent = String(e);
});
