# firmware/float-q: the float Q-learning the seed paper 000_2777f31e0e014d2d compares Compact
# Q-Learning against, on compact-q's main loop, wire path and board layer (PIC16F877 only).
#
# It does not fit the PIC16F877 with sdcc 4.2.0's pic14 port (README.md): gplink finds no room for
# its data nor for its code. So there is no image to commit; these targets show the failure and
# keep it checked:
#
#   make fit     compile fq_pic16f877.c (the whole program) and fq_bench.c (the learner alone),
#                print what each module needs (data bytes, code words, from gpvo), try to link them
#   make check   the same, and fail unless both links still fail for want of memory (if a change
#                makes one fit, build an image and commit it instead: this check then says so)
#
# expf, ldexpf and errno are sdcc 4.2.0's own library sources (the cached pic14 build has no libm):
# SDCC_LIBSRC, Debian's sdcc-libraries 4.2.0 (device/lib of the same source package the cache is
# built from).
TETHER_SDCC_PIC14_DIR ?= $(HOME)/.cache/tether/sdcc-pic14
SDCC   := $(TETHER_SDCC_PIC14_DIR)/bin/sdcc
P14LIB := $(TETHER_SDCC_PIC14_DIR)/share/sdcc/lib/pic14
LKR    := /usr/share/gputils/lkr/16f877_g.lkr
SDCC_LIBSRC ?= /usr/share/sdcc/lib/src

BUILD ?= ../build/float-q
ABS_BUILD = $(abspath $(BUILD))
UNITS = fq_pic16f877 fq_bench
SDCC_FLAGS = -mpic14 -p16f877 --std-c99 --no-warn-non-free -I../pic14 -I. -I$(SDCC_LIBSRC)

.PHONY: all fit check clean
all: fit

# Data: every `res` of the module's udata sections plus its 16-byte sharebank; code: its
# executable sections (2 bytes a word), as gpvo lists them.
fit:
	@mkdir -p $(ABS_BUILD)
	@for u in $(UNITS); do \
	  $(SDCC) $(SDCC_FLAGS) -c $$u.c -o $(ABS_BUILD)/$$u.o >/dev/null || exit 2; \
	  gpvo $(ABS_BUILD)/$$u.o | awk -v u=$$u '/^Name/{n=$$2} /^Size of Section/{s=$$4} \
	    /Executable code/{c+=s} /Uninitialized data/{d+=s} \
	    END{printf "%s: the module alone needs %d bytes of data (of 368) and %d words of code (of 8192), before libsdcc\n", u, d, c/2}'; \
	  if (cd $(ABS_BUILD) && gplink -m -s $(LKR) -o $$u.hex $$u.o $(P14LIB)/libsdcc.lib \
	      $(P14LIB)/pic16f877.lib) >$(ABS_BUILD)/$$u.link 2>&1; then echo "$$u: LINKED ($(ABS_BUILD)/$$u.hex)"; \
	  else echo "$$u: does not link:"; sed 's/^/  /' $(ABS_BUILD)/$$u.link; fi; \
	done

check:
	@mkdir -p $(ABS_BUILD); $(MAKE) -s --no-print-directory fit BUILD=$(BUILD) | tee $(ABS_BUILD)/fit.txt; \
	s=0; for u in $(UNITS); do \
	  if grep -q "^$$u: LINKED" $(ABS_BUILD)/fit.txt; then \
	    echo "$$u now fits the chip: commit its image (README.md) and make this check compare it"; s=1; \
	  elif ! grep -A3 "^$$u: does not link" $(ABS_BUILD)/fit.txt | grep -q "No target memory available"; then \
	    echo "$$u fails to link for another reason than memory"; s=1; fi; \
	done; rm -f $(ABS_BUILD)/fit.txt; [ $$s = 0 ] && echo "as documented: neither fits the PIC16F877"; exit $$s

clean:
	rm -rf $(ABS_BUILD)
