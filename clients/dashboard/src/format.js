// Times, numbers and units. Names carry their SI unit as a suffix (traction_force_rms_n is in N,
// guidance_stiffness_n_m in N/m); GetModelInfo's output units take precedence where known.

// Longest suffix first: "_n_m" before "_m", "_m_s" before "_s".
const kUnitSuffixes = [
  ['_n_s_m', 'N·s/m'], ['_rad_s', 'rad/s'], ['_m_s2', 'm/s²'], ['_n_m', 'N/m'], ['_m_s', 'm/s'], ['_nm', 'N·m'], ['_kg_m2', 'kg·m²'],
  ['_hz', 'Hz'], ['_db', 'dB'], ['_kg', 'kg'], ['_rad', 'rad'], ['_deg', '°'], ['_pa', 'Pa'],
  ['_w', 'W'], ['_ms', 'ms'], ['_n', 'N'], ['_m', 'm'], ['_s', 's'],
];

const knownUnits = new Map();  // output name → unit, from GetModelInfo

export function setKnownUnits(outputs) {
  for (const o of outputs || []) if (o.name) knownUnits.set(o.name, prettyUnit(o.unit || ''));
}

// The server's plain-text units for reading: "N*m" → "N·m", "m/s^2" → "m/s²", "1" (a ratio) → "".
export function prettyUnit(unit) {
  if (!unit || unit === '1' || unit === '-') return '';
  return unit.replace(/\*/g, '·').replace(/\^2/g, '²').replace(/\^3/g, '³').replace(/\^-1/g, '⁻¹');
}

function suffixUnit(lower) {
  for (const [suffix, unit] of kUnitSuffixes) if (lower.endsWith(suffix)) return unit;
  return '';
}

export function unitOf(name) {
  if (!name) return '';
  const base = String(name).split('.').pop();
  if (knownUnits.has(base)) return knownUnits.get(base);
  const lower = base.toLowerCase();
  // "amplitude_m_per_n" → m/N, "wheel1_amplitude_rad_per_nm" → rad/(N·m), "margin_per_s" → 1/s
  const per = lower.lastIndexOf('_per_');
  if (per >= 0) {
    const den = suffixUnit(`_${lower.slice(per + 5)}`);
    if (den && lower.slice(per + 5).split('_').length <= 2) {
      const num = suffixUnit(lower.slice(0, per)) || '1';
      return `${num}/${den.includes('·') || den.includes('/') ? `(${den})` : den}`;
    }
  }
  return suffixUnit(lower);
}

// "traction_force_rms_n" → "traction_force_rms_n (N)" for axis labels and headers.
export function withUnit(name, unit = '') {
  const u = unit ? prettyUnit(unit) : unitOf(name);
  return u ? `${name} (${u})` : name;
}

const kSignificantDigits = 5;   // enough to tell two designs apart, short enough to read
const kExpBelow = 1e-3;          // outside [1e-3, 1e6) numbers read better in exponent form
const kExpFrom = 1e6;

export function fmtNumber(v, unit = '') {
  if (v === null || v === undefined || v === '') return '—';
  if (typeof v !== 'number') return String(v);
  let s;
  if (Number.isNaN(v)) s = 'NaN';
  else if (!Number.isFinite(v)) s = v > 0 ? '∞' : '−∞';
  else if (Number.isInteger(v) && Math.abs(v) < kExpFrom) s = String(v);
  else if (v !== 0 && (Math.abs(v) < kExpBelow || Math.abs(v) >= kExpFrom)) s = v.toExponential(kSignificantDigits - 1).replace(/\.?0+e/, 'e').replace('e+', 'e');
  else s = String(Number(v.toPrecision(kSignificantDigits)));
  return unit ? `${s} ${unit}` : s;
}

export function fmtValue(name, v) {
  return fmtNumber(v, typeof v === 'number' ? unitOf(name) : '');
}

export function fmtTime(ms) {
  if (!ms) return '—';
  const d = new Date(ms);
  const p = (n) => String(n).padStart(2, '0');
  // Local time, ISO order: 2026-12-17 19:23:36
  return `${d.getFullYear()}-${p(d.getMonth() + 1)}-${p(d.getDate())} ${p(d.getHours())}:${p(d.getMinutes())}:${p(d.getSeconds())}`;
}

// The time of day, local: 19:23:36
export function fmtClock(ms) {
  return ms ? fmtTime(ms).slice(11) : '';
}

export function fmtDuration(ms) {
  if (!(ms >= 0)) return '—';
  const s = ms / 1000;
  if (s < 60) return `${s.toFixed(s < 10 ? 1 : 0)} s`;
  const m = Math.floor(s / 60);
  if (m < 60) return `${m} min ${Math.round(s - 60 * m)} s`;
  return `${Math.floor(m / 60)} h ${m % 60} min`;
}

export function fmtBytes(n) {
  if (!n) return '0 B';
  const units = ['B', 'KiB', 'MiB', 'GiB'];
  let i = 0;
  while (n >= 1024 && i < units.length - 1) { n /= 1024; ++i; }
  return `${n.toFixed(i ? 1 : 0)} ${units[i]}`;
}

// "JOB_STATE_RUNNING" → "running", "JOB_KIND_OPTIMISATION" → "optimisation".
export function stateName(state) {
  return String(state || 'JOB_STATE_UNSPECIFIED').replace(/^JOB_STATE_/, '').toLowerCase();
}

export function kindName(kind) {
  return String(kind || 'JOB_KIND_UNSPECIFIED').replace(/^JOB_KIND_/, '').toLowerCase();
}

export const kFinalStates = new Set(['succeeded', 'failed', 'cancelled', 'interrupted']);

export function isFinal(state) {
  return kFinalStates.has(stateName(state));
}
