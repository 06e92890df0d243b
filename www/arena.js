// Draws frames on the arena canvas: entities to scale, headings, short trails, flashes on a
// search success and on collisions. Offsets into a frame come from the Rust schema only.
const COLORS = { chaser: '#c83232', target: '#2a9d3a', obstacle: '#2b2b2b' };
const TRAIL = 12; // frames of trail per mover

export class Arena {
  constructor(canvas, frameSchema) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.s = frameSchema;
    this.nf = frameSchema.entity_fields.length;
    this.trails = frameSchema.entity_kinds.map(() => []);
    this.flash = { searched: 0, fear: 0, time: -1e9 };
    this.lastKey = '';
  }

  header(frame, name, at = 0) {
    return frame[at + this.s.header.indexOf(name)];
  }

  field(frame, e, name, at = 0) {
    return frame[at + this.s.header.length + e * this.nf + this.s.entity_fields.indexOf(name)];
  }

  /** Draws the blend of frames `a` and `b` (`u` in [0, 1]) at time `now`. */
  draw(a, b, u, now) {
    const { ctx, canvas, s } = this;
    const dpr = window.devicePixelRatio || 1;
    const size = Math.round(canvas.clientWidth * dpr) || canvas.width;
    if (canvas.width !== size) {
      canvas.width = size;
      canvas.height = size;
    }
    const scale = size / 2; // the arena is [-1, 1]^2
    const X = (x) => (x + 1) * scale;
    const Y = (y) => (1 - y) * scale;
    ctx.clearRect(0, 0, size, size);
    ctx.strokeStyle = '#bbb';
    ctx.lineWidth = 1;
    ctx.strokeRect(X(-0.9), Y(0.9), 1.8 * scale, 1.8 * scale); // where r4 starts
    const key = `${this.header(b, 'episode')}:${this.header(b, 'step')}`;
    if (key !== this.lastKey) {
      this.lastKey = key;
      if (this.header(b, 'step') <= 1) this.trails.forEach((t) => (t.length = 0));
      const searched = this.header(b, 'searched_mask');
      const fear = this.header(b, 'fear_mask');
      if (searched || fear) this.flash = { searched, fear, time: now };
    }
    const flashAge = (now - this.flash.time) / 400;
    s.entity_kinds.forEach((kind, e) => {
      const lerp = (f) => this.field(a, e, f) * (1 - u) + this.field(b, e, f) * u;
      const x = lerp('x');
      const y = lerp('y');
      const r = this.field(b, e, 'radius');
      if (kind !== 'obstacle') {
        const trail = this.trails[e];
        if (!trail.length || trail[trail.length - 1][0] !== x || trail[trail.length - 1][1] !== y) {
          trail.push([x, y]);
          if (trail.length > TRAIL) trail.shift();
        }
        ctx.beginPath();
        trail.forEach(([tx, ty], k) => (k ? ctx.lineTo(X(tx), Y(ty)) : ctx.moveTo(X(tx), Y(ty))));
        ctx.strokeStyle = kind === 'target' ? 'rgba(42,157,58,0.35)' : 'rgba(200,50,50,0.3)';
        ctx.lineWidth = Math.max(1, r * scale * 0.5);
        ctx.stroke();
      }
      ctx.beginPath();
      ctx.arc(X(x), Y(y), r * scale, 0, 2 * Math.PI);
      ctx.fillStyle = COLORS[kind];
      ctx.fill();
      if (kind !== 'obstacle') {
        const h = this.field(b, e, 'heading');
        ctx.beginPath();
        ctx.moveTo(X(x), Y(y));
        ctx.lineTo(X(x + Math.cos(h) * r * 1.7), Y(y + Math.sin(h) * r * 1.7));
        ctx.strokeStyle = '#111';
        ctx.lineWidth = Math.max(1, dpr * 1.5);
        ctx.stroke();
      }
      if (flashAge < 1 && kind === 'chaser') {
        const bit = 1 << e;
        const ring = (color) => {
          ctx.beginPath();
          ctx.arc(X(x), Y(y), r * scale * (1.4 + flashAge), 0, 2 * Math.PI);
          ctx.strokeStyle = color;
          ctx.lineWidth = 3 * dpr * (1 - flashAge);
          ctx.stroke();
        };
        if (this.flash.searched & bit) ring('#1f9d2f');
        else if (this.flash.fear & bit) ring('#e07000');
      }
    });
    ctx.fillStyle = '#333';
    ctx.font = `${Math.round(13 * dpr)}px system-ui, sans-serif`;
    ctx.fillText(`episode ${this.header(b, 'episode')}  step ${this.header(b, 'step')}`, 8 * dpr, 18 * dpr);
  }
}
