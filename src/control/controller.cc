#include "biped/control/controller.h"
