# Standalone build: `make -C dyn2b` (library), `make -C dyn2b test`.
# Output goes to <repo>/build/dyn2b/ (same place as when dyn2b.mk is
# included from the top-level Makefile).
DYN2B_DIR   := .
DYN2B_BUILD := ../build/dyn2b
include dyn2b.mk

.PHONY: all lib shared test clean
.DEFAULT_GOAL := all
all: dyn2b
lib: $(DYN2B_LIB)
shared: $(DYN2B_SO)
test: dyn2b-test
clean: dyn2b-clean
