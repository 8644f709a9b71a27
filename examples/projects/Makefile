# A make-driven build of whole projects: one xeagle2rad run per model.
# examples/Makefile is the pipe-by-pipe template (each small program a
# rule); this one leaves the steps to xeagle2rad, which redoes only what
# changed (content hashes, not dates), so make need only ask.
#
#   make -C examples/projects BIN=../../target/release
#
# Each project directory $(OUT)/MODEL gets the example's xeagle2rad.toml
# with its file paths made absolute, then `xeagle2rad both`:
# MODEL_report.md, MODEL_illuminance.txt, MODEL.rif and the scene files.

BIN    ?= ../../target/release
OUT    ?= ../../out/projects
MODELS ?= tree testroom reception
XEAGLE2RAD_FLAGS ?=

.PHONY: all clean $(MODELS)
all: $(MODELS)

# The options file is copied with `model` and `materials` made absolute,
# so the project directory can live anywhere.
$(OUT)/%/xeagle2rad.toml: ../%/xeagle2rad.toml
	@mkdir -p $(@D)
	sed -e 's|^model = "\(.*\)"|model = "$(abspath ../$*)/\1"|' \
	    -e 's|^materials = \["\(.*\)"\]|materials = ["$(abspath ../$*)/\1"]|' $< > $@

# Always asked: xeagle2rad itself knows whether anything changed.
$(MODELS): %: $(OUT)/%/xeagle2rad.toml
	$(BIN)/xeagle2rad both $(XEAGLE2RAD_FLAGS) $(OUT)/$*
	@sed -n '/^| [0-9]/p' $(OUT)/$*/$*_report.md | head -1 | sed 's/^/$*: /'

clean:
	rm -rf $(OUT)
