// Grounding: landmark mentions named the way people name them, matched to
// proposition ids and names; the /translate and /plan contract (props
// objects, entity names, groundings, ambiguity and unmatched errors).
#include "selp/translate/grounding.h"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "selp/automata/equivalence.h"
#include "selp/ltl/parser.h"
#include "selp/service/backend_registry.h"
#include "selp/service/plan_service.h"
#include "selp/service/translate_service.h"
#include "selp/translate/lifting.h"

#include "support/equivalence.h"
#include "support/slow_build.h"
#include "support/test_data.h"

namespace selp::translate {
namespace {

using nlohmann::json;

std::vector<Landmark> Props(std::initializer_list<const char*> ids) {
  std::vector<Landmark> out;
  for (const char* id : ids) out.push_back(MakeLandmark(id));
  return out;
}

// "text -> prop" for each mention, in command order, or the error reason.
std::vector<std::string> Mentions(std::string_view text,
                                  const std::vector<Landmark>& landmarks) {
  auto lifted = LiftGrounded(text, landmarks);
  if (!lifted) return {"error: " + lifted.error().reason};
  std::vector<std::string> out;
  for (const Grounding& g : lifted->groundings) {
    out.push_back(g.text + " -> " + g.prop);
  }
  return out;
}

using Strings = std::vector<std::string>;

// The lifted text of `text`, or the error reason.
std::string Lifted(std::string_view text,
                   const std::vector<Landmark>& landmarks) {
  auto lifted = LiftGrounded(text, landmarks);
  return lifted ? lifted->text : "error: " + lifted.error().reason;
}

TEST(GroundingTest, ExtraWordsAroundAName) {
  auto landmarks = Props({"marlow_theatre", "harbour_cafe", "city_hall"});
  EXPECT_EQ(
      Mentions("go to the Ruth K. Marlow Theater, then city hall", landmarks),
      (Strings{"Ruth K. Marlow Theater -> marlow_theatre",
               "city hall -> city_hall"}));
  auto lifted = LiftGrounded("visit the Ruth K. Marlow Theater", landmarks);
  ASSERT_TRUE(lifted.has_value());
  EXPECT_EQ(lifted->text, "visit a");
  const double score = lifted->groundings.at(0).score;
  EXPECT_GT(score, kMinGroundingScore);
  EXPECT_LT(score, 1.0);  // the extra words cost something
}

TEST(GroundingTest, SpellingVariants) {
  auto landmarks =
      Props({"marlow_theatre", "harbour_cafe", "civic_centre", "colour_lab"});
  EXPECT_EQ(Mentions("visit the marlow theater", landmarks),
            (Strings{"marlow theater -> marlow_theatre"}));
  EXPECT_EQ(
      Mentions("go to the Harbor Cafe and the civic center", landmarks),
      (Strings{"Harbor Cafe -> harbour_cafe", "civic center -> civic_centre"}));
  EXPECT_EQ(Mentions("never enter the color lab", landmarks),
            (Strings{"color lab -> colour_lab"}));
}

// A word no dictionary knows, an edit or two from a name word: a typo.
TEST(GroundingTest, MisspeltNames) {
  auto landmarks = Props({"urban_outfitters", "occidental_petroleum_heliport",
                          "plaza_la_reina", "marlow_theatre"});
  EXPECT_EQ(Mentions("stay away from urban outfiters", landmarks),
            (Strings{"urban outfiters -> urban_outfitters"}));
  EXPECT_EQ(Mentions("fly to the occidental petrolium heliport", landmarks),
            (Strings{"occidental petrolium heliport -> "
                     "occidental_petroleum_heliport"}));
  EXPECT_EQ(Mentions("go to plaza la reyna", landmarks),
            (Strings{"plaza la reyna -> plaza_la_reina"}));
  // A real word is no typo, and a spelled name beats a near one.
  auto near = Props({"marlow_hall", "barlow_hall"});
  EXPECT_EQ(Mentions("go to marlow hall", near),
            (Strings{"marlow hall -> marlow_hall"}));
}

// A misspelt keyword of property or mission English outside the mentions
// is read in its spelling; a name no dictionary knows is still a name.
TEST(GroundingTest, MisspeltKeywordsAreNoLandmarks) {
  auto letters = Props({"a", "b"});
  EXPECT_EQ(Lifted("it is always the caswe that a holds", letters),
            "it is always the case that a holds");
  EXPECT_EQ(Lifted("a holds and eventaully b holds", letters),
            "a holds and eventually b holds");
  EXPECT_EQ(Lifted("a holds untill b holds", letters), "a holds until b holds");
  // ("than" is no "then"; a capitalised unknown word is a name.)
  EXPECT_EQ(Lifted("a holds more often than b", letters),
            "a holds more often than b");
  EXPECT_EQ(Lifted("go to a, then to Stayy Hall", letters),
            "error: translate.unmatched_landmark");
  // Short grammar words with two letters swapped; a real word stays.
  auto rooms = Props({"kitchen", "lobby"});
  EXPECT_EQ(Lifted("go to teh kitchen adn tehn hte lobby", rooms),
            "go to the a and then the b");
  EXPECT_EQ(Lifted("go to the kitchen form the lobby", rooms),
            "go to a form b");
}

// An aside that restates ("i.e.", "e.g.") is no part of the command; a
// requirement's "shall" stays with its lifted predicate.
TEST(GroundingTest, AsidesGoAndShallStays) {
  auto props = Props({"level_rises", "reactor_tripped"});
  EXPECT_EQ(Lifted("if the level rises, the reactor shall be tripped (i.e., "
                   "shut down) in the next step",
                   props),
            "if a, b shall be true in the next step");
  auto rooms = Props({"kitchen", "lobby"});
  EXPECT_EQ(Lifted("go to the kitchen (e.g. to eat), then the lobby", rooms),
            "go to a, then b");
}

// A short id word no dictionary knows names the words it cuts short
// ("ack" for "acknowledged"); a known short word does not.
TEST(GroundingTest, CutShortIdWords) {
  auto props = Props({"req", "ack"});
  EXPECT_EQ(Mentions("every request is eventually acknowledged", props),
            (Strings{"request -> req", "acknowledged -> ack"}));
  // And the other way round, keeping some letters: "recv", "rcv".
  auto names = Props({"receive_flag", "send_flag"});
  EXPECT_EQ(Mentions("the recv flag is set after the send flag", names),
            (Strings{"recv flag -> receive_flag", "send flag -> send_flag"}));
  EXPECT_EQ(Mentions("the rcv flag is set", names),
            (Strings{"rcv flag -> receive_flag"}));
  // (A name's short word abbreviates only a word it cuts short: "Ten Ren"
  // is no "response".)
  std::vector<Landmark> city{MakeLandmark("chinatown")};
  city.push_back(MakeLandmark("ten_ren", std::vector<std::string>{"Ten Ren"}));
  EXPECT_EQ(Mentions("the response to Chinatown is Ten Ren", city),
            (Strings{"Chinatown -> chinatown", "Ten Ren -> ten_ren"}));
}

// The article before a unit or an adjective and its noun is no
// proposition `a`; "visit a later" names it.
TEST(GroundingTest, TheArticleIsNoPropositionA) {
  auto letters = Props({"a", "b"});
  EXPECT_EQ(Lifted("a holds, and at a later step b holds", letters),
            "a holds, and at an later step b holds");
  EXPECT_EQ(Lifted("make a single visit to a", letters),
            "make an single visit to a");
  EXPECT_EQ(Lifted("visit b and visit a later", letters),
            "visit a and visit b later");
}

// "every room" names no one room; the rooms it lists are the mentions.
TEST(GroundingTest, AQuantifiedCategoryIsNoMention) {
  auto rooms = Props({"blue_room", "green_room", "red_room"});
  EXPECT_EQ(
      Mentions("visit every room: red, green and blue", rooms),
      (Strings{"red -> red_room", "green -> green_room", "blue -> blue_room"}));
}

// "both kitchens", "all three rooms": a collective mention names every
// landmark it matches about equally; "any kitchen" names one of them.
TEST(GroundingTest, CollectiveMentionsNameEveryLandmarkTheyMatch) {
  auto kitchens = Props({"kitchen_1", "kitchen_2", "hall"});
  EXPECT_EQ(Mentions("visit both kitchens", kitchens),
            (Strings{"kitchens -> kitchen_1", "kitchens -> kitchen_2"}));
  EXPECT_EQ(Lifted("visit both kitchens, then the hall", kitchens),
            "visit both a and b, then c");
  EXPECT_EQ(Lifted("enter any kitchen", kitchens), "enter a or b");
  auto rooms = Props({"blue_room", "green_room", "red_room"});
  EXPECT_EQ(Lifted("avoid all three rooms", rooms), "avoid a and b and c");
  // A count that does not fit, or a singular with no quantifier, is still
  // ambiguous.
  for (const char* text : {"visit both rooms", "visit the room"}) {
    EXPECT_EQ(Lifted(text, rooms), "error: translate.ambiguous_landmark");
  }
}

TEST(GroundingTest, PartialNames) {
  auto rooms = Props({"blue_room", "green_room", "red_room"});
  EXPECT_EQ(Mentions("cross the blue into the green", rooms),
            (Strings{"blue -> blue_room", "green -> green_room"}));
  auto lifted = LiftGrounded("go to the green area", rooms);
  ASSERT_TRUE(lifted.has_value());
  EXPECT_EQ(lifted->groundings.at(0).text, "green area");
  EXPECT_EQ(lifted->groundings.at(0).prop, "green_room");
  EXPECT_EQ(lifted->text, "go to a");
}

TEST(GroundingTest, NumberWordsAndOrdinals) {
  auto landmarks = Props({"landmark_1", "landmark_2", "landmark_3"});
  EXPECT_EQ(
      Mentions("go to landmark two and then landmark 3", landmarks),
      (Strings{"landmark two -> landmark_2", "landmark 3 -> landmark_3"}));
  auto floors = Props({"floor_1", "floor_2", "room_3", "room_4"});
  EXPECT_EQ(Mentions("fly to the second floor, then room 3", floors),
            (Strings{"second floor -> floor_2", "room 3 -> room_3"}));
  EXPECT_EQ(Mentions("visit room four after the 1st floor", floors),
            (Strings{"room four -> room_4", "1st floor -> floor_1"}));
}

TEST(GroundingTest, CategoryWordForTheOnlyLandmarkOfItsKind) {
  auto landmarks = Props({"goldleaf_bakery", "roxy_nightclub", "city_hall"});
  EXPECT_EQ(
      Mentions("go to the bakery then the nightclub", landmarks),
      (Strings{"bakery -> goldleaf_bakery", "nightclub -> roxy_nightclub"}));
}

TEST(GroundingTest, AbbreviationsAreInitials) {
  auto landmarks = Props({"central_piedmont_community_college", "city_hall",
                          "museum_of_fine_arts"});
  EXPECT_EQ(Mentions("visit CPCC and then the MFA", landmarks),
            (Strings{"CPCC -> central_piedmont_community_college",
                     "MFA -> museum_of_fine_arts"}));
}

TEST(GroundingTest, CompoundsWrittenApartOrTogether) {
  auto landmarks = Props({"goldleaf_bakery", "sun_flower_cafe"});
  EXPECT_EQ(
      Mentions("go to Gold Leaf Bakery then the Sunflower Cafe", landmarks),
      (Strings{"Gold Leaf Bakery -> goldleaf_bakery",
               "Sunflower Cafe -> sun_flower_cafe"}));
  // Matched whole, not as "bakery" with its neighbours taken in.
  auto lifted = LiftGrounded("go to the gold leaf bakery", landmarks);
  ASSERT_TRUE(lifted.has_value());
  EXPECT_EQ(lifted->groundings.at(0).text, "gold leaf bakery");
  EXPECT_EQ(lifted->groundings.at(0).score, 1.0);
  // A verb and its particle written together, the verb inflected.
  EXPECT_EQ(Mentions("before the plane takes off, check the flaps",
                     Props({"takeoff", "flaps"})),
            (Strings{"takes off -> takeoff", "flaps -> flaps"}));
  EXPECT_EQ(Lifted("the plane takes off", Props({"takeoff"})), "a holds");
}

TEST(GroundingTest, PluralsPossessivesAndAmpersands) {
  auto landmarks =
      Props({"marlow_theatre", "barnes_and_noble", "lab", "tom_bakery"});
  EXPECT_EQ(
      Mentions("avoid the labs until you reach Marlow's Theatre", landmarks),
      (Strings{"labs -> lab", "Marlow's Theatre -> marlow_theatre"}));
  EXPECT_EQ(Mentions("go to Barnes & Noble, then Tom's Bakery", landmarks),
            (Strings{"Barnes & Noble -> barnes_and_noble",
                     "Tom's Bakery -> tom_bakery"}));
  // An id without the "and" still takes "&".
  EXPECT_EQ(Mentions("go to Barnes & Noble", Props({"barnes_noble"})),
            (Strings{"Barnes & Noble -> barnes_noble"}));
}

TEST(GroundingTest, WordNetSynonyms) {
  auto landmarks = Props({"corner_shop", "city_hall"});
  EXPECT_EQ(Mentions("stop by the corner store", landmarks),
            (Strings{"corner store -> corner_shop"}));
}

TEST(GroundingTest, UserNamesAndTheLongestName) {
  std::vector<Landmark> landmarks = {
      MakeLandmark("hall_a", std::vector<std::string>{"Emerson College"}),
      MakeLandmark("hall_b",
                   std::vector<std::string>{"Emerson College - Union Hall"}),
      MakeLandmark("cafe")};
  EXPECT_EQ(Mentions("visit Emerson College - Union Hall, then Emerson College",
                     landmarks),
            (Strings{"Emerson College - Union Hall -> hall_b",
                     "Emerson College -> hall_a"}));
}

TEST(GroundingTest, SentencesStopBetweenMentionsNotInsideANamesOwnStop) {
  std::vector<Landmark> landmarks = {
      MakeLandmark("academy", std::vector<std::string>{"Creativo! Academy"}),
      MakeLandmark("cafe")};
  EXPECT_EQ(Mentions("go to the cafe and then to Creativo! Academy", landmarks),
            (Strings{"cafe -> cafe", "Creativo! Academy -> academy"}));
  // Between two mentions a full stop stays a stop for the reader.
  EXPECT_EQ(Lifted("go to the cafe. avoid Creativo! Academy", landmarks),
            "go to a. avoid b");
}

TEST(GroundingTest, AmbiguousMentionIsAnErrorWithTheCandidates) {
  auto landmarks = Props({"marlow_theatre", "globe_theatre", "city_hall"});
  auto lifted = LiftGrounded("go to the theatre then city hall", landmarks);
  ASSERT_FALSE(lifted.has_value());
  EXPECT_EQ(lifted.error().reason, "translate.ambiguous_landmark");
  EXPECT_EQ(lifted.error().code, ErrorCode::kInvalidArgument);
  ASSERT_EQ(lifted.error().violations.size(), 2u);
  EXPECT_EQ(lifted.error().violations[0].pointer, "/text");
  EXPECT_NE(lifted.error().message.find("marlow_theatre"), std::string::npos);
  EXPECT_NE(lifted.error().message.find("globe_theatre"), std::string::npos);
  // The span points at the mention.
  const Span span = *lifted.error().violations[0].span;
  EXPECT_EQ(std::string("go to the theatre then city hall")
                .substr(span.begin, span.end - span.begin),
            "theatre");
  // Named fully, it is not ambiguous.
  EXPECT_EQ(Mentions("go to the globe theatre", landmarks),
            (Strings{"globe theatre -> globe_theatre"}));
}

TEST(GroundingTest, UnmatchedMentionIsAnErrorNotADroppedWord) {
  auto landmarks = Props({"marlow_theatre", "city_hall"});
  auto capital = LiftGrounded("go to Zorblax Tower, then city hall", landmarks);
  ASSERT_FALSE(capital.has_value());
  EXPECT_EQ(capital.error().reason, "translate.unmatched_landmark");
  EXPECT_NE(capital.error().message.find("Zorblax Tower"), std::string::npos);
  auto place = LiftGrounded("visit city hall and then the library", landmarks);
  ASSERT_FALSE(place.has_value());
  EXPECT_EQ(place.error().reason, "translate.unmatched_landmark");
  EXPECT_NE(place.error().message.find("library"), std::string::npos);
  // Ordinary words are not landmarks.
  EXPECT_EQ(
      Mentions("go to city hall first and stay there until the end", landmarks),
      (Strings{"city hall -> city_hall"}));
  // The lenient Lift keeps them as words.
  LiftedCommand lenient =
      Lift("go to Zorblax Tower, then city hall", landmarks);
  EXPECT_EQ(lenient.text, "go to zorblax tower, then a");
}

// Propositions named by whole clauses, the way specifications name them.
std::vector<Landmark> Named(
    std::initializer_list<std::pair<const char*, const char*>> names) {
  std::vector<Landmark> out;
  for (const auto& [id, name] : names) {
    out.push_back(MakeLandmark(id, std::vector<std::string>{name}));
  }
  return out;
}

TEST(GroundingTest, ClauseNamesLiftToStatedPropositions) {
  auto door =
      Named({{"door", "the door is open"}, {"alarm", "the alarm is on"}});
  auto lifted =
      LiftGrounded("whenever the door is open, the alarm is on", door);
  ASSERT_TRUE(lifted.has_value());
  EXPECT_EQ(lifted->text, "whenever a is true, b is true");
  // The clause keeps its negation and adverbs.
  lifted = LiftGrounded("the door isn't open until the alarm is on", door);
  ASSERT_TRUE(lifted.has_value());
  EXPECT_EQ(lifted->text, "a is not true until b is true");
  // Pieces of an id around grammar are one mention.
  auto ids = Props({"door_open", "alarm_on"});
  EXPECT_EQ(Mentions("the door is never open", ids),
            (Strings{"door is never open -> door_open"}));
  lifted = LiftGrounded("the door is never open", ids);
  ASSERT_TRUE(lifted.has_value());
  EXPECT_EQ(lifted->text, "a is never true");
  // A clause with a verb: "goes off", "was pressed"; not a place's name.
  auto events = Named(
      {{"alarm", "the alarm goes off"}, {"button", "a button is pressed"}});
  lifted =
      LiftGrounded("if the button was pressed, the alarm goes off", events);
  ASSERT_TRUE(lifted.has_value());
  EXPECT_EQ(lifted->text, "if a is true, b is true");
  lifted = LiftGrounded("go to the yellow rooms",
                        Props({"yellow_rooms", "blue_room"}));
  ASSERT_TRUE(lifted.has_value());
  EXPECT_EQ(lifted->text, "go to a");
  // Any auxiliary's negation stays, however its apostrophe is typed.
  auto deeds =
      Named({{"p", "the guard locked the gate"}, {"q", "the alarm is armed"}});
  lifted = LiftGrounded(
      "if the guard didn't lock the gate, the alarm won't be armed", deeds);
  ASSERT_TRUE(lifted.has_value());
  EXPECT_EQ(lifted->text, "if a is not true, b is not true");
  lifted = LiftGrounded(
      "the alarm isn\u2019t armed until the guard locked the gate", deeds);
  ASSERT_TRUE(lifted.has_value());
  EXPECT_EQ(lifted->text, "a is not true until b is true");
  // So do its adverbs, inside the name's words too.
  auto stop = Named({{"p", "the emergency button is pressed"},
                     {"q", "the system shuts down"}});
  lifted = LiftGrounded(
      "if the emergency button is ever pressed, the system eventually shuts "
      "down",
      stop);
  ASSERT_TRUE(lifted.has_value());
  EXPECT_EQ(lifted->text, "if a is ever true, b is eventually true");
  // An aside in parentheses of three words or more is a clause of its
  // own; a name's parentheses are its own.
  EXPECT_EQ(Lifted("no grant before a request (a request may never come)",
                   Props({"grant", "request"})),
            "no a before b, b may never come");
  EXPECT_EQ(Lifted("go to Rsp(p) twice", Props({"rsp_p"})), "go to a twice");
  // A short label before the first colon names the requirement; "LTL"
  // is no landmark.
  EXPECT_EQ(
      Lifted("REQ-12: the pump shall stop", Named({{"p", "the pump stops"}})),
      "a shall be true");
  EXPECT_EQ(
      Lifted("Lab note, property P3: sooner or later p holds", Props({"p"})),
      "sooner or later a holds");
  EXPECT_EQ(Lifted("how do I write in LTL that p holds", Props({"p"})),
            "how do i write in ltl that a holds");
  // A contraction written together is its words.
  EXPECT_EQ(Lifted("once you're done at the pharmacy, head to the bank",
                   Props({"pharmacy", "bank"})),
            "once you are done at a, head to b");
  // The same name twice is two mentions.
  EXPECT_EQ(Mentions("visit the red room only after the red room",
                     Props({"red_room", "blue_room"})),
            (Strings{"red room -> red_room", "red room -> red_room"}));
}

// A grammar word after a copula completes a mention's name ("moving" is a
// command word); a whole name and a piece after it spell a longer name.
TEST(GroundingTest, CompoundIdsAcrossACopula) {
  auto train = Props({"train_moving", "door_open"});
  EXPECT_EQ(Lifted("the doors are never open while the train is moving", train),
            "a is never true while b is true");
  EXPECT_EQ(Mentions("the train is moving", train),
            (Strings{"train is moving -> train_moving"}));
  auto brake = Props({"accelerate", "brake", "brake_released"});
  EXPECT_EQ(Mentions("do not accelerate until the brake is released", brake),
            (Strings{"accelerate -> accelerate",
                     "brake is released -> brake_released"}));
  EXPECT_EQ(Mentions("the brake is applied", brake),
            (Strings{"brake -> brake"}));
  // Pieces of one name around grammar and one other word of its clause.
  EXPECT_EQ(Lifted("the sensor reports an error at most once",
                   Props({"sensor_error"})),
            "a is true at most once");
  EXPECT_EQ(Lifted("once the reset button has been pressed",
                   Props({"reset_pressed"})),
            "once a is true");
  // An arrow is "implies".
  EXPECT_EQ(Lifted("req -> ack next step, always", Props({"req", "ack"})),
            "a implies b next step, always");
  // A kept value: "stays", "remains", "must remain" ("Extended Stay" is a
  // name).
  EXPECT_EQ(Lifted("the door stays closed", Props({"door_closed"})),
            "a stays true");
  EXPECT_EQ(Lifted("the valve must remain closed", Props({"valve_closed"})),
            "a stays true");
  EXPECT_EQ(
      Lifted("go to Extended Stay America", Props({"extended_stay_america"})),
      "go to a");
  // A word no name has whose antonym a name has is that word, denied.
  EXPECT_EQ(Lifted("the door is closed", Props({"door_open"})),
            "a is not true");
  EXPECT_EQ(Lifted("the autopilot is disengaged", Props({"autopilot_engaged"})),
            "a is not true");
  EXPECT_EQ(
      Lifted("go inside the west side market", Props({"west_side_market"})),
      "go inside a");
  EXPECT_EQ(Mentions("the door is closed", Props({"door_open", "door_closed"})),
            (Strings{"door is closed -> door_closed"}));
  // A noun modifying the next mention's head is its word when its own
  // landmark is named more fully elsewhere; "a b c" lists three.
  EXPECT_EQ(
      Lifted("the train doors are never open while the train is moving", train),
      "a is never true while b is true");
  EXPECT_EQ(Lifted("a train may enter the block only after the block signal "
                   "has turned green",
                   Props({"train_enters_block", "signal_green"})),
            "a is true only after b is true");
  EXPECT_EQ(Mentions("visit a b c", Props({"a", "b", "c"})),
            (Strings{"a -> a", "b -> b", "c -> c"}));
  // A modal or a negation links too, and a whole name side by side with
  // the rest of a longer one spells it out.
  EXPECT_EQ(Lifted("the train is not moving", train), "a is not true");
  EXPECT_EQ(Lifted("the landing gear must be down", Props({"gear_down"})),
            "the landing a is true");
  auto door = Props({"kitchen_door_closed", "kitchen"});
  EXPECT_EQ(Mentions("if the kitchen door is closed go to the kitchen", door),
            (Strings{"kitchen door is closed -> kitchen_door_closed",
                     "kitchen -> kitchen"}));
  // A preposition that leaves the name unfinished completes nothing, and a
  // shared subject is no whole name; the name's pieces around its clause's
  // grammar and one other word ("location") are one mention.
  auto process = Named(
      {{"inside", "process in inner sanctum"}, {"at_l4", "process at l4"}});
  EXPECT_EQ(Lifted("no process is at location l4", process), "no a is true");
  EXPECT_EQ(Lifted("no process is at l4 yet", process), "no a is true yet");
  auto request = Named(
      {{"made", "a request is made"}, {"granted", "the request is granted"}});
  EXPECT_EQ(Lifted("every request will eventually be granted", request),
            "every a will eventually be b");
}

TEST(GroundingTest, ASharedSubjectFollowsItsPredicate) {
  auto message = Named(
      {{"sent", "a message is sent"}, {"received", "the message is received"}});
  EXPECT_EQ(Mentions("if a message is sent, the message will eventually be "
                     "received",
                     message),
            (Strings{"message is sent -> sent",
                     "the message will eventually be received -> received"}));
  // "every request": the request no other mention names.
  auto request = Named(
      {{"asked", "a request is made"}, {"granted", "the request is granted"}});
  EXPECT_EQ(Mentions("every request will eventually be granted", request),
            (Strings{"request -> asked", "granted -> granted"}));
  // Nothing decides: still ambiguous.
  auto alone = LiftGrounded("the message arrives", message);
  ASSERT_FALSE(alone.has_value());
  EXPECT_EQ(alone.error().reason, "translate.ambiguous_landmark");
}

// "the hall lamp and the porch lamp are never lit": "lit" is both lamps',
// the predicate of their coordination.
TEST(GroundingTest, ACoordinatedSubjectSharesItsPredicate) {
  auto lamps = Props({"hall_lit", "porch_lit"});
  EXPECT_EQ(Mentions("the hall lamp and the porch lamp are never lit together",
                     lamps),
            (Strings{"hall -> hall_lit", "porch -> porch_lit"}));
  EXPECT_EQ(Mentions("either the hall lamp or the porch lamp is lit", lamps),
            (Strings{"hall -> hall_lit", "porch -> porch_lit"}));
  // One of them named: the other lamp's predicate is still ambiguous.
  auto one = LiftGrounded("the hall lamp and the garden are lit", lamps);
  ASSERT_FALSE(one.has_value());
  EXPECT_EQ(one.error().reason, "translate.ambiguous_landmark");
  // Far from the subjects, the word is no predicate of theirs.
  auto far = LiftGrounded(
      "the hall lamp and the porch lamp stay off; after that something is lit",
      lamps);
  ASSERT_FALSE(far.has_value());
  EXPECT_EQ(far.error().reason, "translate.ambiguous_landmark");
}

// "the bakery on Oak Avenue": an address is part of its landmark's mention.
TEST(GroundingTest, AnAddressAfterAMentionIsItsOwn) {
  EXPECT_EQ(Mentions("avoid the building site on Oak Avenue",
                     Props({"building_site"})),
            (Strings{"building site on Oak Avenue -> building_site"}));
  EXPECT_EQ(Mentions("go to the diner on Route 66 and then the motel",
                     Props({"diner", "motel"})),
            (Strings{"diner on Route 66 -> diner", "motel -> motel"}));
  // Not a place named apart: "and Oak Avenue" is one more landmark.
  auto apart = LiftGrounded("go to the diner and Oak Avenue", Props({"diner"}));
  ASSERT_FALSE(apart.has_value());
  EXPECT_EQ(apart.error().reason, "translate.unmatched_landmark");
}

// A clause name keeps a "need" ("the ramp need never be lowered": no
// requirement) and an "only" ("may only be written"); a dash sets a clause
// apart.
TEST(GroundingTest, AClauseNameKeepsNeedAndOnly) {
  EXPECT_EQ(Lifted("the ramp need never be lowered", Props({"ramp_lowered"})),
            "a is need never true");
  EXPECT_EQ(Lifted("files may only be written while the disk is mounted",
                   Props({"file_written", "disk_mounted"})),
            "a is only true while b is true");
  EXPECT_EQ(
      Lifted("go to the hall \u2014 then the porch", Props({"hall", "porch"})),
      "go to a, then b");
}

// Two pieces of one name side by side, in either order, are one mention.
TEST(GroundingTest, PiecesSideBySideAreOneMention) {
  EXPECT_EQ(Mentions("a failed build is reported", Props({"build_failed"})),
            (Strings{"failed build -> build_failed"}));
  // A partial piece that with the next spells all of that one's name.
  EXPECT_EQ(
      Mentions("if an occlusion is detected, the occlusion alarm sounds until "
               "the alarm is acknowledged",
               Props({"occlusion_alarm", "occlusion_detected",
                      "alarm_acknowledged"})),
      (Strings{"occlusion is detected -> occlusion_detected",
               "occlusion alarm -> occlusion_alarm",
               "alarm is acknowledged -> alarm_acknowledged"}));
  // A carrier noun is its signal's; a word's initial joins the next word.
  EXPECT_EQ(Mentions("the grant line goes high", Props({"grant"})),
            (Strings{"grant line -> grant"}));
  EXPECT_EQ(Mentions("the emergency stop is pressed", Props({"estop"})),
            (Strings{"emergency stop -> estop"}));
}

// "A requested floor will be served": a participle naming its subject's
// state opens a rule for every such subject.
TEST(GroundingTest, AnOpeningParticipleOpensARule) {
  EXPECT_EQ(Lifted("A requested floor will be served sometime",
                   Props({"floor_requested", "floor_served"})),
            "whenever a holds, b is true sometime");
  // (Not a participle, or not opening: no rule.)
  EXPECT_EQ(Lifted("the requested floor will be served sometime",
                   Props({"floor_requested", "floor_served"})),
            "a b is true sometime");
}

// A list of the propositions' ids in parentheses is a legend.
TEST(GroundingTest, AListOfIdsInParenthesesIsALegend) {
  EXPECT_EQ(Lifted("the pump stops or the valve opens (stop, open)",
                   Props({"stop", "open"})),
            "a holds or b holds");
  EXPECT_EQ(
      Lifted("go to the kitchen (and the hall)", Props({"kitchen", "hall"})),
      "go to a, and b");
}

// A place the speaker takes back is no landmark to ground.
TEST(GroundingTest, WordsTakenBackNeedNoLandmark) {
  EXPECT_EQ(Mentions("fly to the library, actually scratch that, go to the gym",
                     Props({"gym"})),
            (Strings{"gym -> gym"}));
  auto kept =
      LiftGrounded("fly to the library, then go to the gym", Props({"gym"}));
  ASSERT_FALSE(kept.has_value());
  EXPECT_EQ(kept.error().reason, "translate.unmatched_landmark");
}

// "nobody is home" for `someone_home`: a negative pronoun denies its
// positive one.
TEST(GroundingTest, ANegativePronounDeniesItsPositiveOne) {
  EXPECT_EQ(Lifted("the alarm is armed when nobody is home",
                   Props({"alarm_armed", "someone_home"})),
            "a is true when not b is true");
  EXPECT_EQ(Lifted("nothing is queued", Props({"something_queued"})),
            "not a is true");
}

// "keeps transmitting the beacon" for `transmit`: a progressive names its
// verb, and the verb's object is no landmark.
TEST(GroundingTest, AProgressiveNamesItsVerbAndTakesItsObject) {
  auto ids = Props({"transmit", "ack_received"});
  EXPECT_EQ(
      Mentions("the radio keeps transmitting the beacon until an ack "
               "is received",
               ids),
      (Strings{"transmitting -> transmit", "ack is received -> ack_received"}));
  // A gerund still names no place: "parking" is no park.
  EXPECT_TRUE(Mentions("go to the parking", Props({"park"})).empty());
}

TEST(GroundingTest, TheSubjectOfAGroundedPredicateIsNoLandmark) {
  auto states = Named({{"x1", "locked"}, {"x2", "open"}, {"x3", "unlocked"}});
  EXPECT_EQ(Mentions("if the door is locked, it will not open until someone "
                     "unlocks it",
                     states),
            (Strings{"locked -> x1", "open -> x2", "unlocks -> x3"}));
  // A place after "the" still is one.
  auto park =
      LiftGrounded("go to the library and then the park", Props({"park"}));
  ASSERT_FALSE(park.has_value());
  EXPECT_EQ(park.error().reason, "translate.unmatched_landmark");
}

// "the door is closed", "after the door opens" with propositions named by
// their predicates alone: the subject goes, the proposition is stated.
TEST(GroundingTest, ASubjectBeforeItsGroundedPredicateLiftsToAStatement) {
  auto states = Props({"open", "alarm", "closed"});
  EXPECT_EQ(Lifted("after the door opens, the alarm must not sound until the "
                   "door is closed",
                   states),
            "after a holds, b must not sound until c is true");
  EXPECT_EQ(Lifted("the door is never closed", states), "a is never true");
  // (A predicate with its object, or after an adverb; a subject after "the
  // moment".)
  EXPECT_EQ(Lifted("the kiosk never prints a ticket before a coin is inserted",
                   Props({"ticket_printed", "coin_inserted"})),
            "a never holds before b is true");
  EXPECT_EQ(Lifted("the pump stops while the sensor reports a leak",
                   Props({"pump_stopped", "leak_reported"})),
            "a while b holds");
  EXPECT_EQ(Lifted("from the moment a payment settles, it is never refunded",
                   Props({"settled", "refunded"})),
            "from the moment a holds, it is never b");
  // An object keeps its words: "go to the blue rooms".
  EXPECT_EQ(Lifted("go to the blue rooms", Props({"rooms"})),
            "go to the blue a");
}

TEST(GroundingTest, ADefiniteHeadNounNamesTheOneMentionedBefore) {
  auto landmarks = Props({"landmark_1", "landmark_2", "red_room"});
  EXPECT_EQ(Mentions("go to landmark two, avoid the red room until you have "
                     "been to the landmark",
                     landmarks),
            (Strings{"landmark two -> landmark_2", "red room -> red_room",
                     "landmark -> landmark_2"}));
  // With none of its kind before it, it is still ambiguous.
  auto alone = LiftGrounded("go to the landmark", landmarks);
  ASSERT_FALSE(alone.has_value());
  EXPECT_EQ(alone.error().reason, "translate.ambiguous_landmark");
}

TEST(GroundingTest, ParticiplesNameTheirVerbsNouns) {
  auto ids = Props({"request", "answer", "grant"});
  EXPECT_EQ(Mentions("each request is answered sooner or later", ids),
            (Strings{"request -> request", "answered -> answer"}));
  EXPECT_EQ(Mentions("every request is eventually granted", ids),
            (Strings{"request -> request", "granted -> grant"}));
  // A noun names the event of its verb (WordNet's derivations).
  auto events = Props({"acknowledgement", "arrival", "lot_b"});
  EXPECT_EQ(
      Mentions("once the robot arrives, the alarm is acknowledged", events),
      (Strings{"arrives -> arrival", "acknowledged -> acknowledgement"}));
  // An agent is no event of its verb: "a receiver" is not "received".
  auto message = Props({"sent", "received"});
  EXPECT_EQ(Mentions("if it is sent to a receiver, it is received", message),
            (Strings{"sent -> sent", "received -> received"}));
  // A gerund is no verb's noun: "parking" does not name the park.
  auto lot = LiftGrounded("go to the parking lot", Props({"park", "lot_b"}));
  ASSERT_FALSE(lot.has_value() && !lot->groundings.empty() &&
               lot->groundings[0].prop == "park");
}

TEST(GroundingTest, Deterministic) {
  auto landmarks = Props({"blue_room", "green_room", "landmark_2"});
  const std::string text = "cross the blue into the green, then landmark two";
  auto x = LiftGrounded(text, landmarks);
  auto y = LiftGrounded(text, landmarks);
  ASSERT_TRUE(x && y);
  EXPECT_EQ(x->text, y->text);
  EXPECT_EQ(x->mapping, y->mapping);
  ASSERT_EQ(x->groundings.size(), y->groundings.size());
  for (std::size_t i = 0; i < x->groundings.size(); ++i) {
    EXPECT_EQ(x->groundings[i].prop, y->groundings[i].prop);
    EXPECT_EQ(x->groundings[i].score, y->groundings[i].score);
  }
}

}  // namespace
}  // namespace selp::translate

namespace selp::service {
namespace {

using nlohmann::json;

TEST(GroundingServiceTest, PropsObjectsWithNamesAndGroundingsInCommandOrder) {
  json body = {{"text", "Go to the Ruth K. Marlow Theater, then the bakery"},
               {"props",
                {{{"id", "marlow_theatre"}, {"names", {"Marlow Theatre"}}},
                 "goldleaf_bakery",
                 {{"id", "x7"}, {"names", {"Harbour Cafe"}}}}},
               {"seed", 1}};
  auto r = TranslateJson(body, {});
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  const json& g = (*r)["groundings"];
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0]["text"], "Ruth K. Marlow Theater");
  EXPECT_EQ(g[0]["prop"], "marlow_theatre");
  EXPECT_EQ(g[1]["prop"], "goldleaf_bakery");
  for (const json& e : g) {
    EXPECT_GE(e["score"].get<double>(), 0.0);
    EXPECT_LE(e["score"].get<double>(), 1.0);
  }
  EXPECT_EQ((*r)["lifted"]["text"], "go to a, then b");
  EXPECT_TRUE(testing::EquivalentLtlf(
      (*r)["formula"], "F (marlow_theatre & F goldleaf_bakery)"));

  // A user-given name grounds a prop whose id says nothing.
  auto named =
      TranslateJson({{"text", "visit the harbor cafe"},
                     {"props", {{{"id", "x7"}, {"names", {"Harbour Cafe"}}}}}},
                    {});
  ASSERT_TRUE(named.has_value()) << named.error().ToString();
  EXPECT_TRUE(testing::EquivalentLtlf((*named)["formula"], "F x7"));
}

TEST(GroundingServiceTest, PropositionsNamedByClausesReadAsProperties) {
  const json props = {{{"id", "x1"}, {"names", {"The door is open"}}},
                      {{"id", "x2"}, {"names", {"The alarm goes off"}}},
                      {{"id", "x3"}, {"names", {"A request is made"}}},
                      {{"id", "x4"}, {"names", {"The request is granted"}}}};
  auto formula = [&](const char* text) -> std::string {
    auto r = TranslateJson({{"text", text}, {"props", props}, {"seed", 1}}, {});
    if (!r) return "error: " + r.error().reason;
    return (*r)["formula"];
  };
  EXPECT_TRUE(testing::EquivalentLtlf(
      formula("whenever the door is open, the alarm goes off"),
      "G (x1 -> x2)"));
  EXPECT_TRUE(testing::EquivalentLtlf(
      formula("the door is open until the alarm goes off"), "x1 U x2"));
  EXPECT_TRUE(
      testing::EquivalentLtlf(formula("the door is never open"), "G !x1"));
  EXPECT_TRUE(testing::EquivalentLtlf(
      formula("every request will eventually be granted"), "G (x3 -> F x4)"));
}

TEST(GroundingServiceTest, PropsEntriesAreStrict) {
  auto unknown = TranslateJson(
      {{"text", "go to a"}, {"props", {{{"id", "a"}, {"nick", "x"}}}}}, {});
  ASSERT_FALSE(unknown.has_value());
  EXPECT_EQ(unknown.error().reason, "request.invalid_field");
  EXPECT_EQ(unknown.error().violations.at(0).pointer, "/props/0/nick");
  auto bad_id = TranslateJson(
      {{"text", "go to a"}, {"props", {"a", {{"id", "Not An Id"}}}}}, {});
  ASSERT_FALSE(bad_id.has_value());
  EXPECT_EQ(bad_id.error().violations.at(0).pointer, "/props/1/id");
  auto number = TranslateJson({{"text", "go to a"}, {"props", {1}}}, {});
  ASSERT_FALSE(number.has_value());
  EXPECT_EQ(number.error().violations.at(0).pointer, "/props/0");
}

TEST(GroundingServiceTest, AmbiguousAndUnmatchedAre400s) {
  auto ambiguous =
      TranslateJson({{"text", "go to the theatre"},
                     {"props", {"marlow_theatre", "globe_theatre"}}},
                    {});
  ASSERT_FALSE(ambiguous.has_value());
  EXPECT_EQ(ambiguous.error().reason, "translate.ambiguous_landmark");
  EXPECT_EQ(HttpStatusFor(ambiguous.error().code), 400);
  auto unmatched = TranslateJson(
      {{"text", "go to the Zorblax Tower and then the globe theatre"},
       {"props", {"marlow_theatre", "globe_theatre"}}},
      {});
  ASSERT_FALSE(unmatched.has_value());
  EXPECT_EQ(unmatched.error().reason, "translate.unmatched_landmark");
  EXPECT_EQ(HttpStatusFor(unmatched.error().code), 400);
}

json NamedDroneEnv() {
  return {{"domain", "drone"},
          {"rooms",
           {{{"id", "room_a"},
             {"position", {1, 0, 0.5}},
             {"names", {"Marlow Theatre"}}},
            {{"id", "room_b"},
             {"position", {2, 0, 0.5}},
             {"aliases", {"the kitchen"}}}}}};
}

TEST(GroundingServiceTest, EnvironmentEntitiesTakeNames) {
  auto r = TranslateJson({{"text", "go to the Marlow Theater then the kitchen"},
                          {"env", NamedDroneEnv()}},
                         {});
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  EXPECT_EQ((*r)["groundings"][0]["prop"], "room_a");
  EXPECT_EQ((*r)["groundings"][1]["prop"], "room_b");
}

TEST(GroundingServiceTest, PlanCarriesGroundingsInItsTranslation) {
  BackendRegistry backends = BackendRegistry::WithEmbedded();
  auto r = PlanJson({{"env", NamedDroneEnv()},
                     {"task", "go to the Marlow Theater then the kitchen"}},
                    backends, {});
  ASSERT_TRUE(r.has_value()) << r.error().ToString();
  const json& g = (*r)["translation"]["task"]["groundings"];
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0]["prop"], "room_a");
  EXPECT_EQ(g[0]["text"], "Marlow Theater");
  auto ambiguous = PlanJson(
      {{"env", NamedDroneEnv()}, {"task", "go to the room"}}, backends, {});
  ASSERT_FALSE(ambiguous.has_value()) << ambiguous->dump();
  EXPECT_EQ(ambiguous.error().reason, "translate.ambiguous_landmark");
  EXPECT_EQ(ambiguous.error().violations.at(0).pointer, "/task");
}

}  // namespace
}  // namespace selp::service

// Measurement over the shared development data (skipped without it): the
// OpenStreetMap commands of 11 cities, each grounded against its city's
// whole vocabulary (every landmark, with and without its name), and the
// CleanUp commands against their own props. A row is grounded right when
// its mentions name exactly the row's propositions. End to end, the voted
// formula (20 samples) must be equivalent to the row's formula.
namespace selp::translate {
namespace {

bool GroundedRight(const json& row, const std::vector<Landmark>& landmarks) {
  auto lifted = LiftGrounded(row["utterance"].get<std::string>(), landmarks);
  if (!lifted) return false;
  std::set<std::string> got, want;
  for (const Grounding& g : lifted->groundings) got.insert(g.prop);
  for (const json& p : row["props"]) want.insert(p.get<std::string>());
  return got == want;
}

// Every `stride`-th row (SELP_GROUNDING_STRIDE; default 1, and 4 in slow
// sanitizer builds, where the whole file takes about 7 minutes).
std::size_t Stride() {
  const char* s = std::getenv("SELP_GROUNDING_STRIDE");
  return s != nullptr ? std::max(1, std::atoi(s)) : testing::kSlowBuild ? 4 : 1;
}

TEST(GroundingAccuracyTest, Lang2LtlOsmDevAgainstTheWholeCity) {
  auto dir = testing::SharedDataDir();
  if (!dir || !std::filesystem::exists(*dir / "nl2ltl" / "osm_envs_dev.json")) {
    GTEST_SKIP() << "shared data not available";
  }
  std::ifstream envs_file(*dir / "nl2ltl" / "osm_envs_dev.json");
  const json envs = json::parse(envs_file);
  std::map<std::string, std::vector<Landmark>> named, bare;
  std::map<std::string, json> props;
  for (const auto& [city, entries] : envs.items()) {
    for (const json& e : entries) {
      named[city].push_back(
          MakeLandmark(e["id"], e.value("names", std::vector<std::string>{})));
      bare[city].push_back(MakeLandmark(e["id"]));
      props[city].push_back(e);
    }
  }
  const bool verbose = std::getenv("SELP_TRANSLATE_VERBOSE") != nullptr;
  int n = 0, right_named = 0, right_bare = 0, e2e = 0, index = 0;
  double ms = 0;
  const auto rows =
      testing::ReadJsonl(*dir / "nl2ltl" / "lang2ltl_osm_dev.jsonl");
  for (std::size_t i = 0; i < rows.size(); i += Stride()) {
    const json& row = rows[i];
    const std::string city = row["env"];
    ++n;
    const bool ok = GroundedRight(row, named[city]);
    right_named += ok;
    right_bare += GroundedRight(row, bare[city]);
    const auto start = std::chrono::steady_clock::now();
    auto answer = service::TranslateJson({{"text", row["utterance"]},
                                          {"props", props[city]},
                                          {"samples", 20},
                                          {"seed", ++index}},
                                         {});
    ms += std::chrono::duration<double, std::milli>(
              std::chrono::steady_clock::now() - start)
              .count();
    const bool good =
        answer && testing::EquivalentLtlf((*answer)["formula"], row["ltl"]);
    e2e += good;
    if (verbose && !ok) {
      std::cout << "GROUNDING MISS " << row["utterance"] << "\n  "
                << (answer ? (*answer)["groundings"].dump()
                           : answer.error().message)
                << "\n  want " << row["props"] << "\n";
    }
  }
  std::cout << "lang2ltl_osm_dev: " << n << " commands (stride " << Stride()
            << ")\n  grounded right, names given: " << 100.0 * right_named / n
            << " %\n  grounded right, ids only: " << 100.0 * right_bare / n
            << " %\n  end to end (voted, names given): " << 100.0 * e2e / n
            << " %\n  mean time per command: " << ms / n << " ms\n";
  EXPECT_GE(100.0 * right_named / n, 99.0);  // measured 99.9
  EXPECT_GE(100.0 * e2e / n, 95.0);          // measured 97.1
}

TEST(GroundingAccuracyTest, Lang2LtlCleanupGrounded) {
  auto dir = testing::SharedDataDir();
  const auto file = dir ? *dir / "nl2ltl" / "lang2ltl_cleanup_grounded.jsonl"
                        : std::filesystem::path();
  if (!dir || !std::filesystem::exists(file)) {
    GTEST_SKIP() << "shared data not available";
  }
  int n = 0, right = 0;
  for (const json& row : testing::ReadJsonl(file)) {
    std::vector<Landmark> landmarks;
    for (const json& p : row["props"]) landmarks.push_back(MakeLandmark(p));
    ++n;
    right += GroundedRight(row, landmarks);
  }
  std::cout << "lang2ltl_cleanup_grounded: " << n
            << " commands, grounded right: " << 100.0 * right / n << " %\n";
  EXPECT_GE(100.0 * right / n, 99.0);  // measured 99.6
}

}  // namespace
}  // namespace selp::translate
