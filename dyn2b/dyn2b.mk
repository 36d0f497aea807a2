# dyn2b build rules, meant to be included by the top-level Makefile:
#     include dyn2b/dyn2b.mk
#     my_solver: ... $(DYN2B_LIB) ; $(CC) $(DYN2B_CFLAGS) -I$(DYN2B_INC) ... $(DYN2B_LIB) $(DYN2B_LDLIBS)
# Paths are relative to the including Makefile's directory; dyn2b/Makefile
# overrides DYN2B_DIR/DYN2B_BUILD so that `make -C dyn2b` writes to the same
# build/dyn2b/ at the repository root.
DYN2B_DIR    ?= dyn2b
DYN2B_BUILD  ?= build/dyn2b
DYN2B_INC    := $(DYN2B_DIR)/include
DYN2B_LIB    := $(DYN2B_BUILD)/libdyn2b.a
DYN2B_SO     := $(DYN2B_BUILD)/libdyn2b.so
DYN2B_LDLIBS := -llapack -lblas -lm
DYN2B_CC     ?= gcc
DYN2B_CFLAGS := -std=c99 -O2 -Wall -Wextra -Werror -pedantic -fPIC

DYN2B_SRCS    := $(DYN2B_DIR)/src/linalg.c $(DYN2B_DIR)/src/export.c
DYN2B_OBJS    := $(patsubst $(DYN2B_DIR)/src/%.c,$(DYN2B_BUILD)/%.o,$(DYN2B_SRCS))
DYN2B_HEADERS := $(wildcard $(DYN2B_INC)/dyn2b/*.h)

# Every artefact is written to a unique temporary name and renamed into
# place, so concurrent builds (generator, pytest, other make runs) never see
# a half-written object or archive.
DYN2B_TMP = $@.tmp$$$$

$(DYN2B_BUILD)/%.o: $(DYN2B_DIR)/src/%.c $(DYN2B_HEADERS)
	@mkdir -p $(DYN2B_BUILD)
	$(DYN2B_CC) $(DYN2B_CFLAGS) -I$(DYN2B_INC) -c $< -o $(DYN2B_TMP) && mv -f $(DYN2B_TMP) $@

$(DYN2B_LIB): $(DYN2B_OBJS)
	ar rcs $(DYN2B_TMP) $^ && mv -f $(DYN2B_TMP) $@

$(DYN2B_SO): $(DYN2B_OBJS)
	$(DYN2B_CC) -shared -o $(DYN2B_TMP) $^ $(DYN2B_LDLIBS) && mv -f $(DYN2B_TMP) $@

$(DYN2B_BUILD)/test_kernels: $(DYN2B_DIR)/tests/test_kernels.c $(DYN2B_LIB) $(DYN2B_HEADERS)
	$(DYN2B_CC) $(DYN2B_CFLAGS) -I$(DYN2B_INC) $< -o $(DYN2B_TMP) $(DYN2B_LIB) $(DYN2B_LDLIBS) && mv -f $(DYN2B_TMP) $@

.PHONY: dyn2b dyn2b-test dyn2b-clean
dyn2b: $(DYN2B_LIB) $(DYN2B_SO)
dyn2b-test: $(DYN2B_BUILD)/test_kernels
	$(DYN2B_BUILD)/test_kernels
dyn2b-clean:
	rm -rf $(DYN2B_BUILD)
