# firmware/crawler-q: the Qbert crawler's on-device Q-learning for the ATmega328P.
#
#   make          build ../images/atmega328p/crawler-q.{elf,hex,map}
#   make images   the same (the committed image)
#   make check    rebuild into a temporary folder and fail if any byte of
#                 .elf, .hex or .map differs from the committed one
#   make size     avr-size of the committed image
#   make test     the learner (learner.c) built for this machine against its
#                 host test (test_learner.c)
#   make clean
#
# It reuses io-server's board code as it is (servo.c on Timer1, encoder.c in
# its quadrature build, uart.c at 9600 baud, clock.c, pins.c, counters.c),
# the qbert pin map (../io-server/robots/qbert.h) and the protocol library.
# Reproducible the same way as io-server (see ../images/PROVENANCE.md).

AVR_CC      ?= avr-gcc
AVR_OBJCOPY ?= avr-objcopy
AVR_SIZE    ?= avr-size
CC          ?= cc

NAME   = crawler-q
IMAGES ?= ../images/atmega328p
BUILD  ?= ../build/crawler-q
ABS_BUILD  = $(abspath $(BUILD))
ABS_IMAGES = $(abspath $(IMAGES))

IO  = ../io-server
LIB = ../lib
LIB_SRC = $(LIB)/tether_crc.c $(LIB)/tether_cobs.c $(LIB)/tether_pc.c \
          $(LIB)/tether_frame.c $(LIB)/tether_stream.c \
          $(LIB)/tether_msg_req.c $(LIB)/tether_msg_rep.c
SRC = main.c learner.c $(IO)/uart.c $(IO)/clock.c $(IO)/pins.c $(IO)/servo.c \
      $(IO)/encoder.c $(IO)/counters.c $(LIB_SRC)
HDR = $(wildcard *.h) $(wildcard $(IO)/*.h) $(IO)/robots/qbert.h $(wildcard $(LIB)/*.h)

# UBRR0 207 with U2X0: 16 MHz / (8 * 208) = 9,615 baud (+0.16 %).
CFLAGS  = -std=c99 -Wall -Wextra -Werror -pedantic -mmcu=atmega328p \
          -DF_CPU=16000000UL -Os -g0 -ffunction-sections -fdata-sections \
          -DUART_UBRR=207u -DUART_RX_RING=256u -DENCODER_QUADRATURE \
          -I. -I$(IO) -I$(LIB)
LDFLAGS = -mmcu=atmega328p -Wl,--gc-sections

.PHONY: all images check size test clean

all: $(ABS_IMAGES)/$(NAME).elf

images: all

$(ABS_IMAGES)/$(NAME).elf: $(SRC) $(HDR) Makefile
	mkdir -p $(ABS_BUILD) $(ABS_IMAGES)
	for f in $(SRC); do \
	  $(AVR_CC) $(CFLAGS) -c $$f -o $(ABS_BUILD)/$$(basename $$f .c).o || exit 1; \
	done
	cd $(ABS_BUILD) && $(AVR_CC) $(LDFLAGS) -Wl,-Map=$(NAME).map -o $(NAME).elf \
	  $(foreach f,$(SRC),$(basename $(notdir $(f))).o)
	cp $(ABS_BUILD)/$(NAME).elf $(ABS_BUILD)/$(NAME).map $(ABS_IMAGES)/
	$(AVR_OBJCOPY) -O ihex -R .eeprom $(ABS_IMAGES)/$(NAME).elf $(ABS_IMAGES)/$(NAME).hex
	$(AVR_SIZE) $(ABS_IMAGES)/$(NAME).elf

check:
	@tmp=$$(mktemp -d); \
	$(MAKE) -s --no-print-directory images IMAGES=$$tmp/images BUILD=$$tmp/build >/dev/null || { rm -rf $$tmp; exit 1; }; \
	s=0; for e in elf hex map; do \
	  f=$(NAME).$$e; \
	  if cmp -s $$tmp/images/$$f $(IMAGES)/$$f; then echo "same: $$f"; \
	  else echo "DIFFERS from its sources: $(IMAGES)/$$f (run make -C firmware/crawler-q images)"; s=1; fi; \
	done; rm -rf $$tmp; exit $$s

size:
	$(AVR_SIZE) $(IMAGES)/$(NAME).elf

test:
	mkdir -p $(ABS_BUILD)/host
	$(CC) -std=c99 -Wall -Wextra -Werror -pedantic -O2 -I. learner.c test_learner.c -o $(ABS_BUILD)/host/test_learner
	$(ABS_BUILD)/host/test_learner

clean:
	rm -rf $(ABS_BUILD)
