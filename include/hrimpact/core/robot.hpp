// Robot end-effector kinematics: the motions of docs/model.md §1 and §9 (see motion.hpp).
#pragma once

#include "hrimpact/core/motion.hpp"
