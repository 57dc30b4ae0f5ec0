# firmware/compact-q: the Compact Q-Learning of the seed paper 000_2777f31e0e014d2d on Alice,
# one set of sources for two MCUs (the board layer hal_<mcu>.c and pin map pins_<mcu>.h differ).
#
#   make pic        ../images/pic16f877/compact-q.{hex,cod,map,lst} with the cached sdcc pic14
#                   (tools/build-sdcc-pic14.sh) and gputils
#   make avr        ../images/atmega328p/compact-q.{elf,hex,map} with avr-gcc
#   make images     both
#   make check      rebuild both into a temporary folder, fail if a byte differs
#   make check-avr  the ATmega328P image only (what CI runs without sdcc)
#   make check-pic  the PIC16F877 image only (needs the sdcc cache)
#   make size       avr-size of the ATmega image, the RAM / program lines of the PIC map
#
# Reproducible as io-server's (see ../images/PROVENANCE.md): -g0, no dates, sources by the same
# relative names, links run inside the object folder.
TETHER_SDCC_PIC14_DIR ?= $(HOME)/.cache/tether/sdcc-pic14
SDCC   := $(TETHER_SDCC_PIC14_DIR)/bin/sdcc
P14LIB := $(TETHER_SDCC_PIC14_DIR)/share/sdcc/lib/pic14
LKR    := /usr/share/gputils/lkr/16f877_g.lkr

AVR_CC      ?= avr-gcc
AVR_OBJCOPY ?= avr-objcopy
AVR_SIZE    ?= avr-size

IMAGES ?= ../images
BUILD  ?= ../build/compact-q
ABS_BUILD  = $(abspath $(BUILD))
ABS_IMAGES = $(abspath $(IMAGES))

COMMON = cq_main.c cq_learn.c cq_wire.c
HDR = $(wildcard *.h) ../pic14/pic16f877.h
PIC_SRC = $(COMMON) hal_pic16f877.c
# sdcc shares temporaries only within a module: the PIC build is one (cq_pic16f877.c includes the rest).
PIC_UNIT = cq_pic16f877.c
AVR_SRC = $(COMMON) hal_atmega328p.c

SDCC_FLAGS = -mpic14 -p16f877 --std-c99 --no-warn-non-free
AVR_CFLAGS = -std=c99 -Wall -Wextra -Werror -pedantic -mmcu=atmega328p -DF_CPU=16000000UL -Os -g0 \
             -ffunction-sections -fdata-sections -I.
AVR_LDFLAGS = -mmcu=atmega328p -Wl,--gc-sections

.PHONY: all pic avr images check check-avr check-pic size clean

all: images
images: pic avr

# sdcc compiles each source to an object in the build folder (gpasm -c, which sdcc runs, deletes a
# .hex / .cod beside the object it writes: the image is linked afterwards, then copied).
pic: $(PIC_UNIT) $(PIC_SRC) $(HDR) Makefile
	mkdir -p $(ABS_BUILD)/pic $(ABS_IMAGES)/pic16f877
	$(SDCC) $(SDCC_FLAGS) -I../pic14 -c $(PIC_UNIT) -o $(ABS_BUILD)/pic/$(basename $(PIC_UNIT)).o
	cd $(ABS_BUILD)/pic && gplink -q -m -s $(LKR) -o compact-q.hex \
	  $(basename $(PIC_UNIT)).o $(P14LIB)/libsdcc.lib $(P14LIB)/pic16f877.lib
	cp $(ABS_BUILD)/pic/compact-q.hex $(ABS_BUILD)/pic/compact-q.cod $(ABS_BUILD)/pic/compact-q.map \
	  $(ABS_IMAGES)/pic16f877/

avr: $(AVR_SRC) $(HDR) Makefile
	mkdir -p $(ABS_BUILD)/avr $(ABS_IMAGES)/atmega328p
	for f in $(AVR_SRC); do \
	  $(AVR_CC) $(AVR_CFLAGS) -c $$f -o $(ABS_BUILD)/avr/$$(basename $$f .c).o || exit 1; done
	cd $(ABS_BUILD)/avr && $(AVR_CC) $(AVR_LDFLAGS) -Wl,-Map=compact-q.map -o compact-q.elf \
	  $(foreach f,$(AVR_SRC),$(basename $(f)).o)
	cp $(ABS_BUILD)/avr/compact-q.elf $(ABS_BUILD)/avr/compact-q.map $(ABS_IMAGES)/atmega328p/
	$(AVR_OBJCOPY) -O ihex -R .eeprom $(ABS_IMAGES)/atmega328p/compact-q.elf \
	  $(ABS_IMAGES)/atmega328p/compact-q.hex
	$(AVR_SIZE) $(ABS_IMAGES)/atmega328p/compact-q.elf

# The map and the .cod of the PIC image name the toolchain cache's paths, so only its hex is compared.
check-avr:
	@t=$$(mktemp -d); \
	$(MAKE) -s --no-print-directory avr IMAGES=$$t/images BUILD=$$t/build >/dev/null || { rm -rf $$t; exit 1; }; \
	s=0; for e in elf hex map; do f=atmega328p/compact-q.$$e; \
	  if cmp -s $$t/images/$$f $(IMAGES)/$$f; then echo "same: $$f"; \
	  else echo "DIFFERS from its sources: $(IMAGES)/$$f (run make -C firmware/compact-q avr)"; s=1; fi; \
	done; rm -rf $$t; exit $$s

check-pic:
	@t=$$(mktemp -d); \
	$(MAKE) -s --no-print-directory pic IMAGES=$$t/images BUILD=$$t/build >/dev/null || { rm -rf $$t; exit 1; }; \
	f=pic16f877/compact-q.hex; \
	if cmp -s $$t/images/$$f $(IMAGES)/$$f; then echo "same: $$f"; s=0; \
	else echo "DIFFERS from its sources: $(IMAGES)/$$f (run make -C firmware/compact-q pic)"; s=1; fi; \
	rm -rf $$t; exit $$s

check: check-avr check-pic

size:
	$(AVR_SIZE) $(IMAGES)/atmega328p/compact-q.elf
	grep -E "Program Memory|Data Memory|program memory|data memory" $(IMAGES)/pic16f877/compact-q.map || true

clean:
	rm -rf $(ABS_BUILD)
