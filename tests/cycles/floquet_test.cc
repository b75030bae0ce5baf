#include "hybridgait/cycles/floquet.h"
