// Play mode: the visitor steers the target with the arrow keys, or a finger on the arena (the
// target heads for the touch point). The page's state is passed in.
import { MSG } from './protocol.js';
import { $ } from './form.js';
import { viewed } from './runs.js';

export function wireSteering(state) {
  const keys = new Set();
  const fromKeys = () => {
    const dx = (keys.has('ArrowRight') ? 1 : 0) - (keys.has('ArrowLeft') ? 1 : 0);
    const dy = (keys.has('ArrowUp') ? 1 : 0) - (keys.has('ArrowDown') ? 1 : 0);
    viewed(state).postMessage({ type: MSG.STEER, dx, dy });
  };
  window.addEventListener('keydown', (e) => {
    if (!state.playing || !e.key.startsWith('Arrow')) return;
    e.preventDefault();
    keys.add(e.key);
    fromKeys();
  });
  window.addEventListener('keyup', (e) => {
    if (!state.playing || !e.key.startsWith('Arrow')) return;
    keys.delete(e.key);
    fromKeys();
  });
  const touch = (e) => {
    if (!state.playing) return;
    const r = $('arena').getBoundingClientRect();
    const t = e.touches ? e.touches[0] : e;
    if (!t) return;
    const x = ((t.clientX - r.left) / r.width) * 2 - 1;
    const y = 1 - ((t.clientY - r.top) / r.height) * 2;
    const v = state.view.cur;
    const f = state.schema.frame;
    if (!v) return;
    const at = f.header.length + state.schema.world.target * f.entity_fields.length;
    const tx = v[at + f.entity_fields.indexOf('x')];
    const ty = v[at + f.entity_fields.indexOf('y')];
    viewed(state).postMessage({ type: MSG.STEER, dx: x - tx, dy: y - ty });
    e.preventDefault();
  };
  $('arena').addEventListener('touchstart', touch, { passive: false });
  $('arena').addEventListener('touchmove', touch, { passive: false });
  $('arena').addEventListener('touchend', () => viewed(state).postMessage({ type: MSG.STEER, dx: 0, dy: 0 }));
}
