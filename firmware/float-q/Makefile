# firmware/float-q: the float Q-learning the seed paper 000_2777f31e0e014d2d compares Compact
# Q-Learning against, on compact-q's main loop, wire path and board layer (PIC16F877 only), with its
# own IEEE-754 binary32 helpers and exp (fq_float.asm) in place of libsdcc's and sdcc's expf.
#
# The whole program (fq_pic16f877.c, image float-q) fits the chip: 365 of its 368 bytes of data,
# 7,719 of its 8,192 words (README.md, "What it needs"); the learner alone is float-q-bench.
#
#   make ops     ../images/pic16f877/float-q-ops.{hex,cod,map}: libsdcc's float helpers and sdcc's
#                expf alone, timed one by one (the comparison)
#   make ieee    ../images/pic16f877/float-q-ieee.{hex,cod,map}: fq_float.asm checked against Rust's
#                f32 (fq_check.c, tests/tests/float_q_ieee.rs)
#   make bench   ../images/pic16f877/float-q-bench.{hex,cod,map}: the learner alone on fq_float.asm
#                (fq_bench.c, tests/tests/float_q_bench.rs)
#   make whole   ../images/pic16f877/float-q.{hex,cod,map}: the whole float-q (fq_pic16f877.c with
#                fq_float.asm assembled -D FQ_SCRATCH=_fq_io, fq_cell.asm, fq_start.asm)
#   make fit     compile fq_pic16f877.c and link it for the chip, saying what it takes (mapsum.py);
#                if it did not link, against an oversized copy of the linker script (four more
#                data banks, three more code pages: big.lkr) to say what it would need
#   make check   the four images rebuilt byte for byte
#
# fq_ops.c's expf, ldexpf and errno are sdcc 4.2.0's own library sources (the cached pic14 build has
# no libm): SDCC_LIBSRC, Debian's sdcc-libraries 4.2.0 (a dependency of the sdcc package that the
# cache's sdcpp comes from; device/lib of the same source package the cache is built from).
TETHER_SDCC_PIC14_DIR ?= $(HOME)/.cache/tether/sdcc-pic14
SDCC   := $(TETHER_SDCC_PIC14_DIR)/bin/sdcc
P14LIB := $(TETHER_SDCC_PIC14_DIR)/share/sdcc/lib/pic14
LKR    := /usr/share/gputils/lkr/16f877_g.lkr
SDCC_LIBSRC ?= /usr/share/sdcc/lib/src

IMAGES ?= ../images
BUILD ?= ../build/float-q
ABS_IMAGES = $(abspath $(IMAGES))
ABS_BUILD = $(abspath $(BUILD))
UNITS = fq_pic16f877
SDCC_FLAGS = -mpic14 -p16f877 --std-c99 --no-warn-non-free -I../pic14 -I. -I$(SDCC_LIBSRC)

.PHONY: all ops ieee bench whole fit check clean
all: ops ieee bench whole
IMAGES_BUILT = float-q-ops float-q-ieee float-q-bench float-q

# As compact-q's PIC build: the object in the build folder, the link inside it, then copied.
ops: fq_ops.c Makefile ../pic14/pic16f877.h
	mkdir -p $(ABS_BUILD)/ops $(ABS_IMAGES)/pic16f877
	$(SDCC) $(SDCC_FLAGS) -c fq_ops.c -o $(ABS_BUILD)/ops/fq_ops.o
	cd $(ABS_BUILD)/ops && gplink -q -m -s $(LKR) -o float-q-ops.hex fq_ops.o \
	  $(P14LIB)/libsdcc.lib $(P14LIB)/pic16f877.lib
	cp $(ABS_BUILD)/ops/float-q-ops.hex $(ABS_BUILD)/ops/float-q-ops.cod \
	  $(ABS_BUILD)/ops/float-q-ops.map $(ABS_IMAGES)/pic16f877/

# fq_float.asm assembled, then linked before libsdcc (whose float helpers it replaces: gplink then
# takes none of them from the library).
$(ABS_BUILD)/fq_float.o: fq_float.asm fq_scratch_own.inc Makefile
	mkdir -p $(ABS_BUILD)
	gpasm -c fq_float.asm -o $(ABS_BUILD)/fq_float.o
# The whole float-q's: the scratch in its frame buffer (fq_scratch_io.inc, fq_pic16f877.c).
$(ABS_BUILD)/fq_float_io.o: fq_float.asm fq_scratch_io.inc Makefile
	mkdir -p $(ABS_BUILD)
	gpasm -c -D FQ_SCRATCH=_fq_io fq_float.asm -o $(ABS_BUILD)/fq_float_io.o
$(ABS_BUILD)/%.o: %.asm Makefile
	mkdir -p $(ABS_BUILD)
	gpasm -c $< -o $@

# make -s ieee / bench: as ops, one program with fq_float.o.
ieee: fq_check.c fq_exp.h $(ABS_BUILD)/fq_float.o Makefile ../pic14/pic16f877.h
	$(MAKE) --no-print-directory link_one UNIT=fq_check NAME=float-q-ieee
bench: fq_bench.c fq_learn.c fq_learn.h fq_exp.h $(ABS_BUILD)/fq_float.o $(ABS_BUILD)/fq_cell.o \
    Makefile ../pic14/pic16f877.h
	$(MAKE) --no-print-directory link_one UNIT=fq_bench NAME=float-q-bench ASM="fq_float.o fq_cell.o"
# The whole program: fq_learn.c with compact-q's main loop, wire path and board layer.
WHOLE_ASM = fq_float_io.o fq_cell.o fq_start.o
whole: fq_pic16f877.c fq_learn.c fq_learn.h fq_exp.h $(addprefix $(ABS_BUILD)/,$(WHOLE_ASM)) Makefile \
    ../pic14/pic16f877.h ../compact-q/cq_main.c ../compact-q/cq_wire.c ../compact-q/cq_wire.h \
    ../compact-q/hal_pic16f877.c ../compact-q/hal.h ../compact-q/pins_pic16f877.h
	$(MAKE) --no-print-directory link_one UNIT=fq_pic16f877 NAME=float-q ASM="$(WHOLE_ASM)"
ASM = fq_float.o
link_one:
	mkdir -p $(ABS_BUILD)/$(NAME) $(ABS_IMAGES)/pic16f877
	$(SDCC) $(SDCC_FLAGS) -c $(UNIT).c -o $(ABS_BUILD)/$(NAME)/$(UNIT).o
	for o in $(ASM); do cp $(ABS_BUILD)/$$o $(ABS_BUILD)/$(NAME)/$$o || exit 1; done
	cd $(ABS_BUILD)/$(NAME) && gplink -q -m -s $(LKR) -o $(NAME).hex $(UNIT).o $(ASM) \
	  $(P14LIB)/libsdcc.lib $(P14LIB)/pic16f877.lib
	cp $(ABS_BUILD)/$(NAME)/$(NAME).hex $(ABS_BUILD)/$(NAME)/$(NAME).cod \
	  $(ABS_BUILD)/$(NAME)/$(NAME).map $(ABS_IMAGES)/pic16f877/

# Data: every `res` of the module's udata sections plus its 16-byte sharebank; code: its
# executable sections (2 bytes a word), as gpvo lists them.
BIG_BANKS = DATABANK NAME=gpr3 START=0x190 END=0x1EF\nDATABANK NAME=gprx START=0x220 END=0x26F\nDATABANK NAME=gpry START=0x2A0 END=0x2EF\nDATABANK NAME=gprz START=0x320 END=0x36F\nDATABANK NAME=gprw START=0x3A0 END=0x3EF\nDATABANK NAME=gprv START=0x420 END=0x46F
BIG_PAGES = CODEPAGE NAME=page3 START=0x1800 END=0x1FFF\nCODEPAGE NAME=pagex START=0x2800 END=0x2FFF\nCODEPAGE NAME=pagey START=0x3000 END=0x37FF\nCODEPAGE NAME=pagez START=0x3800 END=0x3FFF

fit: $(addprefix $(ABS_BUILD)/,$(WHOLE_ASM))
	@mkdir -p $(ABS_BUILD)
	@sed -e 's/^DATABANK   NAME=gpr3 .*/$(BIG_BANKS)/' -e 's/^CODEPAGE   NAME=page3 .*/$(BIG_PAGES)/' \
	  $(LKR) >$(ABS_BUILD)/big.lkr
	@for u in $(UNITS); do \
	  $(SDCC) $(SDCC_FLAGS) -c $$u.c -o $(ABS_BUILD)/$$u.o >/dev/null || exit 2; \
	  gpvo $(ABS_BUILD)/$$u.o | awk -v u=$$u '/^Name/{n=$$2} /^Size of Section/{s=$$4} \
	    /Executable code/{c+=s} /Uninitialized data/{d+=s} \
	    END{printf "%s: the module alone needs %d bytes of data (of 368) and %d words of code (of 8192), before libsdcc\n", u, d, c/2}'; \
	  if (cd $(ABS_BUILD) && gplink -m -s $(LKR) -o $$u.hex $$u.o $(WHOLE_ASM) $(P14LIB)/libsdcc.lib \
	      $(P14LIB)/pic16f877.lib) >$(ABS_BUILD)/$$u.link 2>&1; then \
	    echo "$$u: links for the chip, it $$(python3 mapsum.py $(ABS_BUILD)/$$u.map $$u)"; \
	  else echo "$$u: does not link:"; sed 's/^/  /' $(ABS_BUILD)/$$u.link; \
	    (cd $(ABS_BUILD) && gplink -m -s big.lkr -o $$u-big.hex $$u.o $(WHOLE_ASM) $(P14LIB)/libsdcc.lib \
	        $(P14LIB)/pic16f877.lib >/dev/null 2>&1) || { echo "$$u: no link even with big.lkr"; exit 2; }; \
	    echo "$$u: linked with big.lkr, it $$(python3 mapsum.py $(ABS_BUILD)/$$u-big.map $$u)"; exit 1; fi; \
	done

# The four images rebuilt into a temporary folder, compared byte for byte (the .cod and .map name the
# toolchain cache's paths: the hex files only).
check:
	@t=$$(mktemp -d); \
	$(MAKE) -s --no-print-directory all IMAGES=$$t/images BUILD=$$t/build >/dev/null || { rm -rf $$t; exit 1; }; \
	s=0; for n in $(IMAGES_BUILT); do f=pic16f877/$$n.hex; \
	if cmp -s $$t/images/$$f $(IMAGES)/$$f; then echo "same: $$f"; \
	else echo "DIFFERS from its sources: $(IMAGES)/$$f (run make -C firmware/float-q all)"; s=1; fi; done; \
	rm -rf $$t; exit $$s

clean:
	rm -rf $(ABS_BUILD)
