# tools/results: `make results` runs the allocation comparison (the ecbs-sim
# grid and the sensitivity, one lockstep run on vcan through the runner, all
# nproc at a time) and writes docs/RESULTS.md with its figures in
# docs/results/ (gnuplot PNG); the runs and their times stay in build/results/.
.PHONY: results
results: all
	@tools/results/results.sh $(BUILD)/results docs/RESULTS.md
