// The analysis case's fields that are not numbers (numeric ones come from GetModelInfo's
// numeric_case_fields): the proto's enums (JSON by enum name) with the library's words, which
// default_case_json uses, and the flags.
export const kEnumFields = {
  wear: [['WEAR_NEW', 'new'], ['WEAR_HALF_WORN', 'half-worn'], ['WEAR_WORN', 'worn']],
  pads: [['PADS_RIGID', 'rigid'], ['PADS_ELASTIC', 'elastic']],
  track_damping: [['TRACK_DAMPING_HYSTERETIC', 'hysteretic'], ['TRACK_DAMPING_VISCOUS', 'viscous']],
  rail_condition: [['RAIL_CONDITION_DRY', 'dry'], ['RAIL_CONDITION_WET', 'wet']],
  motor: [['MOTOR_KLOSS', 'kloss'], ['MOTOR_CIRCUIT', 'circuit']],
  operating_point: [['OPERATING_POINT_ADHESION_LIMIT', 'adhesion-limit'], ['OPERATING_POINT_NOMINAL_TORQUE', 'nominal-torque'],
                    ['OPERATING_POINT_CREEPAGE_RATIO', 'creepage-ratio'], ['OPERATING_POINT_SPEED', 'speed']],
};

export const kFlagFields = ['vertical_undamped', 'equal_phases', 'drive_undamped'];

// Integer case fields (int32 / uint64 in the proto): written without a fraction.
export const kIntegerFields = new Set(['elastic_modes', 'seed']);

// The analyses StartAnalysis runs (wheelset.proto, StartAnalysisRequest.analysis).
export const kAnalyses = [
  'modes', 'receptance', 'track', 'frf', 'spectra', 'forces', 'creep', 'stationary', 'stability', 'forced',
  'free-motion', 'params', 'motor', 'campbell', 'start-up', 'bifurcation', 'hopf', 'identify', 'calibrate',
];
