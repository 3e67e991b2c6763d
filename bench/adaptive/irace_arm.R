# irace 3.5 over the grid of bench/bench_adaptive.sh: one race, its best elite written out.
# Usage: Rscript irace_arm.R SCENARIO PARAMETERS OUT
#   SCENARIO, PARAMETERS: irace's scenario and parameter files (written by arm_irace.py)
#   OUT: gets one line NAME=VALUE per parameter of the best elite configuration
#        (irace's first elite), then experiments=N (irace's own count)
args <- commandArgs(trailingOnly = TRUE)
if (length(args) != 3) stop("usage: Rscript irace_arm.R SCENARIO PARAMETERS OUT")
suppressPackageStartupMessages(library(irace))
scenario <- readScenario(filename = args[1])
parameters <- readParameters(file = args[2])
elites <- irace(scenario = scenario, parameters = parameters)
if (is.null(elites) || nrow(elites) == 0) stop("irace returned no elite configuration")
best <- elites[1, , drop = FALSE]
lines <- vapply(parameters$names, function(p) paste0(p, "=", as.character(best[[p]])), "")
load(scenario$logFile)
lines <- c(lines, paste0("experiments=", iraceResults$state$experimentsUsedSoFar))
writeLines(lines, args[3])
