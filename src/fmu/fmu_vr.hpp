// Value references of the FMU's variables (one place: modelDescription.xml is generated
// from the table in fmu_model.cpp, the FMI 2.0 functions switch on these). A name keeps
// its value reference across models and motions; references are unique over all types.
#pragma once

namespace hrimpact::fmu {

enum Vr : unsigned {
  // outputs, Real
  kForce = 1,        ///< F at the communication point [N]
  kRenderForce = 2,  ///< min(F_max, max(0, kappa F)) [N]
  kX = 3,            ///< tissue compression [m]
  kDisp = 4,         ///< displacement of the impact point [m]
  kVel = 5,          ///< its velocity [m/s]
  kPhi1 = 6,         ///< phi (PMLA) / phi1 (human) [rad]
  kOmega1 = 7,       ///< omega / omega1 [rad/s]
  kPhi2 = 8,         ///< phi2 (human) [rad]
  kOmega2 = 9,       ///< omega2 (human) [rad/s]
  kPeakForce = 10,   ///< largest F since the start [N]
  kMaxDisp = 11,     ///< largest disp since the start [m]
  kTDetect = 12,     ///< reactive: detection time since contact [s], -1 before it
  kTStop = 13,       ///< built-in motions: robot stop time since contact [s], -1 before it
  // outputs, Integer
  kMode1 = 20,   ///< mode (PMLA) / mode1 (human): 0 stick, +-1 slip direction
  kMode2 = 21,   ///< mode2 (human)
  kStatus = 22,  ///< FmuRunStatus of a run ending at the communication point
  // robot position: an input of a driven FMU, an output of a built-in motion
  kS = 30,
  kV = 31,  ///< robot speed: an input of a driven FMU, an output of a built-in motion
  // parameters
  kModelParam0 = 100,  ///< model parameter i has 100 + i (order of ParamInfo)
  kHapticScale = 200,
  kForceMax = 201,
  kRtol = 202,
  kContact = 203,  ///< Integer
  kDepth = 300,
  kDecel = 301,
  kSpeed = 310,
  kDetectForce = 311,
  kLatency = 312,
  kBrake = 313,
  kAfter = 314,  ///< Integer
  kRetractSpeed = 315,
  // a built-in motion's robot body (docs/model.md §11): only in an FMU built with a mass
  kRobotMass = 320,
  kDriveForce = 321,
};

}  // namespace hrimpact::fmu
