#include "app/lap/lap_options.h"
