// Colour ramps for the point cloud (viridis stops, linear in between).

const VIRIDIS = [
  [0.267, 0.005, 0.329], [0.283, 0.141, 0.458], [0.254, 0.265, 0.530], [0.207, 0.372, 0.553],
  [0.164, 0.471, 0.558], [0.128, 0.567, 0.551], [0.135, 0.659, 0.518], [0.267, 0.749, 0.441],
  [0.478, 0.821, 0.318], [0.741, 0.873, 0.150], [0.993, 0.906, 0.144],
];

/** t in [0, 1] -> [r, g, b] in [0, 1]. */
export function viridis(t) {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0)) * (VIRIDIS.length - 1);
  const i = Math.min(VIRIDIS.length - 2, Math.floor(x));
  const f = x - i;
  const a = VIRIDIS[i];
  const b = VIRIDIS[i + 1];
  return [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f];
}

/**
 * Per-point colours: mode 'height' ramps z over its 2nd..98th percentile; 'observations' ramps
 * log(observations) over [0, log of the 98th percentile]. Returns a Float32Array of r, g, b.
 */
export function cloudColours(cloud, mode) {
  const { count, positions, observations } = cloud;
  const colours = new Float32Array(count * 3);
  const byObservations = mode === 'observations' && observations;
  const value = byObservations
    ? (i) => Math.log(Math.max(1, observations[i]))
    : (i) => positions[3 * i + 2];
  // Ramp over the 2nd..98th percentile so a few stray points do not flatten the colours.
  const sample = [];
  const step = Math.max(1, Math.floor(count / 5000));
  for (let i = 0; i < count; i += step) sample.push(value(i));
  sample.sort((a, b) => a - b);
  const lo = byObservations ? 0 : (sample[Math.floor(0.02 * (sample.length - 1))] ?? 0);
  const hi = sample[Math.floor(0.98 * (sample.length - 1))] ?? 1;
  const span = hi > lo ? hi - lo : 1;
  for (let i = 0; i < count; i++) {
    const [r, g, b] = viridis((value(i) - lo) / span);
    colours[3 * i] = r;
    colours[3 * i + 1] = g;
    colours[3 * i + 2] = b;
  }
  return colours;
}
