// Everything a command of aquasim or aquabench needs from the shared
// command-line library: error types and exit codes, the flag tables, strict
// numbers, checked output files and the tool shell.
#pragma once

#include "aquaservo/cli/errors.h"
#include "aquaservo/cli/flag_table.h"
#include "aquaservo/cli/numbers.h"
#include "aquaservo/cli/output.h"
#include "aquaservo/cli/tool.h"
