// Wire outlines of the object from its spec (scene.object): cylinder, cuboid, dome. Returns
// line-segment vertex lists [x0, y0, z0, x1, y1, z1, ...] in world coordinates (z up).
import { num } from './ui.js';

const SEGMENTS = 48;

function circle(out, radius, z) {
  for (let i = 0; i < SEGMENTS; i++) {
    const a = (2 * Math.PI * i) / SEGMENTS;
    const b = (2 * Math.PI * (i + 1)) / SEGMENTS;
    out.push(radius * Math.cos(a), radius * Math.sin(a), z, radius * Math.cos(b), radius * Math.sin(b), z);
  }
}

function verticals(out, radius, z0, z1, count = 8) {
  for (let i = 0; i < count; i++) {
    const a = (2 * Math.PI * i) / count;
    out.push(radius * Math.cos(a), radius * Math.sin(a), z0, radius * Math.cos(a), radius * Math.sin(a), z1);
  }
}

function cuboid(out, { size_x_m: sx, size_y_m: sy, height_m: hz, yaw_deg: yaw }) {
  const c = Math.cos((num(yaw) * Math.PI) / 180);
  const s = Math.sin((num(yaw) * Math.PI) / 180);
  const corners = [[-1, -1], [1, -1], [1, 1], [-1, 1]].map(([u, v]) => {
    const x = (u * num(sx)) / 2;
    const y = (v * num(sy)) / 2;
    return [c * x - s * y, s * x + c * y];
  });
  for (let i = 0; i < 4; i++) {
    const [ax, ay] = corners[i];
    const [bx, by] = corners[(i + 1) % 4];
    out.push(ax, ay, 0, bx, by, 0, ax, ay, num(hz), bx, by, num(hz), ax, ay, 0, ax, ay, num(hz));
  }
}

function dome(out, { radius_m: r, wall_height_m: wall }) {
  const radius = num(r);
  const h = num(wall);
  circle(out, radius, 0);
  circle(out, radius, h);
  verticals(out, radius, 0, h);
  // Meridian arcs and two latitude rings of the hemispherical cap.
  for (let m = 0; m < 8; m++) {
    const a = (2 * Math.PI * m) / 8;
    for (let i = 0; i < 12; i++) {
      const e0 = (Math.PI / 2) * (i / 12);
      const e1 = (Math.PI / 2) * ((i + 1) / 12);
      out.push(radius * Math.cos(e0) * Math.cos(a), radius * Math.cos(e0) * Math.sin(a), h + radius * Math.sin(e0),
        radius * Math.cos(e1) * Math.cos(a), radius * Math.cos(e1) * Math.sin(a), h + radius * Math.sin(e1));
    }
  }
  for (const e of [Math.PI / 6, Math.PI / 3]) circle(out, radius * Math.cos(e), h + radius * Math.sin(e));
}

/** Returns {vertices, label}; an empty vertex list for a mesh (its file is not served). */
export function objectOutline(object = {}) {
  const out = [];
  const shape = object.shape || 'CYLINDER';
  if (shape === 'CYLINDER') {
    const r = num(object.cylinder?.radius_m);
    const hz = num(object.cylinder?.height_m);
    circle(out, r, 0);
    circle(out, r, hz);
    verticals(out, r, 0, hz);
  } else if (shape === 'CUBOID') {
    cuboid(out, object.cuboid || {});
  } else if (shape === 'DOME') {
    dome(out, object.dome || {});
  }
  return { vertices: out, label: shape };
}
