# firmware/io-server: the io-server program for the ATmega328P.
#
#   make                 build io-server-$(ROBOT) (ROBOT=alice by default)
#   make ROBOT=qbert     the same with robots/qbert.h (qbot, qbot9: the quadruped)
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
ROBOTS  = alice qbert qbot qbot9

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
SRC = main.c uart.c clock.c pins.c servo.c encoder.c robot.c counters.c
HDR = $(wildcard *.h robots/*.h $(LIB)/*.h)

CFLAGS  = -std=c99 -Wall -Wextra -Werror -pedantic -mmcu=atmega328p \
          -DF_CPU=16000000UL -Os -g0 -ffunction-sections -fdata-sections \
          -I. -I$(LIB)
LDFLAGS = -mmcu=atmega328p -Wl,--gc-sections

.PHONY: all images check size clean

all: $(ABS_IMAGES)/io-server-$(ROBOT).elf

images:
	for r in $(ROBOTS); do $(MAKE) --no-print-directory ROBOT=$$r all || exit 1; done

# One object per source, in $(BUILD)/<robot>/obj, named after the source's
# file name; then the link inside that folder.
$(ABS_IMAGES)/io-server-$(ROBOT).elf: $(SRC) $(LIB_SRC) $(HDR) Makefile
	mkdir -p $(ABS_BUILD)/$(ROBOT) $(ABS_IMAGES)
	for f in $(SRC) $(LIB_SRC); do \
	  $(AVR_CC) $(CFLAGS) -DROBOT_HEADER='"robots/$(ROBOT).h"' -c $$f \
	    -o $(ABS_BUILD)/$(ROBOT)/$$(basename $$f .c).o || exit 1; \
	done
	cd $(ABS_BUILD)/$(ROBOT) && $(AVR_CC) $(LDFLAGS) \
	  -Wl,-Map=io-server-$(ROBOT).map -o io-server-$(ROBOT).elf \
	  $(foreach f,$(SRC) $(LIB_SRC),$(basename $(notdir $(f))).o)
	cp $(ABS_BUILD)/$(ROBOT)/io-server-$(ROBOT).elf $(ABS_BUILD)/$(ROBOT)/io-server-$(ROBOT).map $(ABS_IMAGES)/
	$(AVR_OBJCOPY) -O ihex -R .eeprom $(ABS_IMAGES)/io-server-$(ROBOT).elf $(ABS_IMAGES)/io-server-$(ROBOT).hex
	$(AVR_SIZE) $(ABS_IMAGES)/io-server-$(ROBOT).elf

check:
	@tmp=$$(mktemp -d); \
	$(MAKE) -s --no-print-directory images IMAGES=$$tmp/images BUILD=$$tmp/build >/dev/null || { rm -rf $$tmp; exit 1; }; \
	s=0; for r in $(ROBOTS); do for e in elf hex map; do \
	  f=io-server-$$r.$$e; \
	  if cmp -s $$tmp/images/$$f $(IMAGES)/$$f; then echo "same: $$f"; \
	  else echo "DIFFERS from its sources: $(IMAGES)/$$f (run make -C firmware/io-server images)"; s=1; fi; \
	done; done; rm -rf $$tmp; exit $$s

size:
	$(AVR_SIZE) $(foreach r,$(ROBOTS),$(IMAGES)/io-server-$(r).elf)

clean:
	rm -rf $(ABS_BUILD)
