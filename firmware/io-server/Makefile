# firmware/io-server: the io-server program for the ATmega328P (this part) and the PIC16F877
# (Makefile.pic, `make pic`).
#
#   make                 build io-server-$(ROBOT) (ROBOT=alice by default)
#   make ROBOT=qbert     the same with robots/qbert.h (qbot, qbot9: the quadruped; epuck)
#   make images          build every robot into ../images/atmega328p/
#                        (io-server-<robot>.elf, .hex, .map), the committed images
#   make check           rebuild every image into a temporary folder and fail if
#                        any byte of .elf, .hex or .map differs from the committed one
#   make size            avr-size of the committed images
#   make clean
#
# Reproducible: -g0 (no paths or build dirs in debug info), no dates or
# random seeds in the sources, sources named by the same relative paths,
# and the link run inside the object folder so the map names objects
# without the folder.  See ../images/PROVENANCE.md.

ROBOT  ?= alice
ROBOTS  = alice qbert qbot qbot9 epuck
# Per-robot compile flags: Qbert's trailing wheel has a two-channel encoder
# (A on D2, B on D3, as crawler-q reads it), so it counts backwards too.
ROBOT_CFLAGS_qbert = -DENCODER_QUADRATURE

AVR_CC      ?= avr-gcc
AVR_OBJCOPY ?= avr-objcopy
AVR_SIZE    ?= avr-size

IMAGES ?= ../images/atmega328p
BUILD  ?= ../build/io-server
ABS_BUILD  = $(abspath $(BUILD))
ABS_IMAGES = $(abspath $(IMAGES))

LIB = ../lib
LIB_SRC = $(LIB)/tether_crc.c $(LIB)/tether_cobs.c $(LIB)/tether_pc.c \
          $(LIB)/tether_frame.c $(LIB)/tether_stream.c \
          $(LIB)/tether_msg_req.c $(LIB)/tether_msg_rep.c
SRC = main.c io_core.c uart.c clock.c pins.c servo.c encoder.c robot.c counters.c
HDR = $(wildcard *.h robots/*.h $(LIB)/*.h)

CFLAGS  = -std=c99 -Wall -Wextra -Werror -pedantic -mmcu=atmega328p \
          -DF_CPU=16000000UL -Os -g0 -ffunction-sections -fdata-sections \
          -I. -I$(LIB)
LDFLAGS = -mmcu=atmega328p -Wl,--gc-sections

.PHONY: all images check check-avr check-pic pic size clean

all: $(ABS_IMAGES)/io-server-$(ROBOT).elf

images:
	for r in $(ROBOTS); do $(MAKE) --no-print-directory ROBOT=$$r all || exit 1; done
	$(MAKE) --no-print-directory pic

# One object per source, in $(BUILD)/<robot>/obj, named after the source's
# file name; then the link inside that folder.
$(ABS_IMAGES)/io-server-$(ROBOT).elf: $(SRC) $(LIB_SRC) $(HDR) Makefile
	mkdir -p $(ABS_BUILD)/$(ROBOT) $(ABS_IMAGES)
	for f in $(SRC) $(LIB_SRC); do \
	  $(AVR_CC) $(CFLAGS) $(ROBOT_CFLAGS_$(ROBOT)) -DROBOT_HEADER='"robots/$(ROBOT).h"' -c $$f \
	    -o $(ABS_BUILD)/$(ROBOT)/$$(basename $$f .c).o || exit 1; \
	done
	cd $(ABS_BUILD)/$(ROBOT) && $(AVR_CC) $(LDFLAGS) \
	  -Wl,-Map=io-server-$(ROBOT).map -o io-server-$(ROBOT).elf \
	  $(foreach f,$(SRC) $(LIB_SRC),$(basename $(notdir $(f))).o)
	cp $(ABS_BUILD)/$(ROBOT)/io-server-$(ROBOT).elf $(ABS_BUILD)/$(ROBOT)/io-server-$(ROBOT).map $(ABS_IMAGES)/
	$(AVR_OBJCOPY) -O ihex -R .eeprom $(ABS_IMAGES)/io-server-$(ROBOT).elf $(ABS_IMAGES)/io-server-$(ROBOT).hex
	$(AVR_SIZE) $(ABS_IMAGES)/io-server-$(ROBOT).elf

check: check-avr check-pic

check-avr:
	@tmp=$$(mktemp -d); \
	for r in $(ROBOTS); do $(MAKE) -s --no-print-directory ROBOT=$$r all IMAGES=$$tmp/images BUILD=$$tmp/build >/dev/null || { rm -rf $$tmp; exit 1; }; done; \
	s=0; for r in $(ROBOTS); do for e in elf hex map; do \
	  f=io-server-$$r.$$e; \
	  if cmp -s $$tmp/images/$$f $(IMAGES)/$$f; then echo "same: $$f"; \
	  else echo "DIFFERS from its sources: $(IMAGES)/$$f (run make -C firmware/io-server images)"; s=1; fi; \
	done; done; rm -rf $$tmp; exit $$s

size:
	$(AVR_SIZE) $(foreach r,$(ROBOTS),$(IMAGES)/io-server-$(r).elf)
	grep -E "Program Memory|Data Memory|program memory|data memory" $(PIC_IMAGES)/io-server-alice.map || true

clean:
	rm -rf $(ABS_BUILD)

# ---- PIC16F877 (README.md "PIC16F877") ----
#   make pic        ../images/pic16f877/io-server-alice.{hex,cod,map}: the one-module build
#                   (io_pic16f877.c) with the cached sdcc pic14 (tools/build-sdcc-pic14.sh) and gputils
#   make check-pic  rebuild it into a temporary folder, fail if a byte of the hex differs (the map
#                   and the .cod name the sdcc cache's and the build folder's paths)
#   make pic-fit    what it needs, also linked against an enlarged linker script (one more data
#                   bank, one more code page), for when a change makes it outgrow the chip
TETHER_SDCC_PIC14_DIR ?= $(HOME)/.cache/tether/sdcc-pic14
PIC_SDCC   = $(TETHER_SDCC_PIC14_DIR)/bin/sdcc
PIC_P14LIB = $(TETHER_SDCC_PIC14_DIR)/share/sdcc/lib/pic14
PIC_LKR    = /usr/share/gputils/lkr/16f877_g.lkr
PIC_FLAGS  = -mpic14 -p16f877 --std-c99 --no-warn-non-free -I. -I$(LIB) -I../compact-q -I../pic14 \
             -DROBOT_HEADER='"robots/alice_pic16f877.h"' -DCQ_WIRE_NO_INIT
PIC_IMAGES ?= ../images/pic16f877
ABS_PIC_IMAGES = $(abspath $(PIC_IMAGES))
PIC_SRC = io_pic16f877.c io_core.c robot.c $(wildcard pic_*.c) ../compact-q/cq_wire.c

# sdcc compiles into the build folder (gpasm -c deletes a .hex / .cod beside the object it writes);
# the link runs there, then the image is copied.
pic: $(PIC_SRC) $(HDR) ../compact-q/cq_wire.h ../compact-q/hal.h ../pic14/pic16f877.h Makefile
	mkdir -p $(ABS_BUILD)/pic $(ABS_PIC_IMAGES)
	$(PIC_SDCC) $(PIC_FLAGS) -c io_pic16f877.c -o $(ABS_BUILD)/pic/io_pic16f877.o
	cd $(ABS_BUILD)/pic && gplink -q -m -s $(PIC_LKR) -o io-server-alice.hex io_pic16f877.o \
	  $(PIC_P14LIB)/libsdcc.lib $(PIC_P14LIB)/pic16f877.lib
	cp $(ABS_BUILD)/pic/io-server-alice.hex $(ABS_BUILD)/pic/io-server-alice.cod \
	  $(ABS_BUILD)/pic/io-server-alice.map $(ABS_PIC_IMAGES)/

check-pic:
	@t=$$(mktemp -d); \
	$(MAKE) -s --no-print-directory pic PIC_IMAGES=$$t/images BUILD=$$t/build >/dev/null || { rm -rf $$t; exit 1; }; \
	f=io-server-alice.hex; \
	if cmp -s $$t/images/$$f $(PIC_IMAGES)/$$f; then echo "same: pic16f877/$$f"; s=0; \
	else echo "DIFFERS from its sources: $(PIC_IMAGES)/$$f (run make -C firmware/io-server pic)"; s=1; fi; \
	rm -rf $$t; exit $$s

PIC_BIG_BANKS = DATABANK NAME=gpr3 START=0x190 END=0x1EF\nDATABANK NAME=gprx START=0x220 END=0x26F
PIC_BIG_PAGES = CODEPAGE NAME=page3 START=0x1800 END=0x1FFF\nCODEPAGE NAME=pagex START=0x2800 END=0x2FFF

.PHONY: pic-fit
pic-fit:
	@mkdir -p $(ABS_BUILD)/pic
	@$(PIC_SDCC) $(PIC_FLAGS) -c io_pic16f877.c -o $(ABS_BUILD)/pic/io_pic16f877.o
	@gpvo $(ABS_BUILD)/pic/io_pic16f877.o | awk '/^Size of Section/{s=$$4} /Executable code/{c+=s} \
	  /Uninitialized data/{d+=s} END{printf "io-server (PIC16F877): the module alone needs %d bytes of data (of 368) and %d words of code (of 8192), before libsdcc\n", d, c/2}'
	@sed -e 's/^DATABANK   NAME=gpr3 .*/$(PIC_BIG_BANKS)/' -e 's/^CODEPAGE   NAME=page3 .*/$(PIC_BIG_PAGES)/' \
	  $(PIC_LKR) >$(ABS_BUILD)/pic/big.lkr
	@cd $(ABS_BUILD)/pic && if gplink -m -s $(PIC_LKR) -o io-server-alice.hex io_pic16f877.o \
	  $(PIC_P14LIB)/libsdcc.lib $(PIC_P14LIB)/pic16f877.lib >link.txt 2>&1; then \
	  echo "io-server (PIC16F877): LINKED ($(ABS_BUILD)/pic/io-server-alice.hex)"; \
	else echo "io-server (PIC16F877): does not link:"; sed 's/^/  /' link.txt; fi
	@cd $(ABS_BUILD)/pic && gplink -q -m -s big.lkr -o big.hex io_pic16f877.o \
	  $(PIC_P14LIB)/libsdcc.lib $(PIC_P14LIB)/pic16f877.lib && \
	  echo "with the enlarged linker script it $$(python3 $(abspath ../float-q/mapsum.py) big.map io_pic16f877)"
