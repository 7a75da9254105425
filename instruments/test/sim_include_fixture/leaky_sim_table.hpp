// Reaches a driver header through another header.
#pragma once
#include "spectrometer/wasatch_model.hpp"
