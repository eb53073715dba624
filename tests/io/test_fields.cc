// Records that describe themselves (io/fields.h): one field table drives
// the checkpoint group, the table of rows, the CSV header and rows and the
// packing for MPI; a record round-trips bit for bit through each, and a
// missing or malformed field is reported by name.

#include <dem/exceptions.h>

#include <gtest/gtest.h>

#include <io/fields.h>
#include <io/history_table.h>
#include <io/json_writer.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  enum class Colour
  {
    red,
    green
  };

  const char *
  field_text(const Colour c)
  {
    return c == Colour::red ? "red" : "green";
  }

  struct Inner
  {
    double              scale = 0;
    std::vector<double> values;

    template <typename Self, typename Visit>
    static void
    for_each_field(Self &self, Visit &&visit)
    {
      visit("scale", self.scale, "1");
      visit("values", self.values, "m");
    }
  };

  struct Row
  {
    double       time   = 0;
    Colour       colour = Colour::red;
    unsigned int count  = 0;

    template <typename Self, typename Visit>
    static void
    for_each_field(Self &self, Visit &&visit)
    {
      visit("time", self.time, "s");
      visit("colour", self.colour, "");
      visit("count", self.count, "");
    }
  };

  /// Every kind of field the tables take.
  struct Everything
  {
    double                                number = 0;
    bool                                  flag   = false;
    std::uint64_t                         big    = 0;
    Colour                                colour = Colour::red;
    std::string                           text;
    std::vector<double>                   numbers;
    std::vector<std::uint32_t>            indices;
    std::vector<dem::Vec2>                points;
    std::array<double, 3>                 triple{};
    std::array<std::vector<dem::Vec2>, 2> faces;
    Inner                                 inner;
    std::vector<Row>                      rows;

    template <typename Self, typename Visit>
    static void
    for_each_field(Self &self, Visit &&visit)
    {
      visit("number", self.number, "m");
      visit("flag", self.flag, "");
      visit("big", self.big, "");
      visit("colour", self.colour, "");
      visit("text", self.text, "");
      visit("numbers", self.numbers, "Pa");
      visit("indices", self.indices, "");
      visit("points", self.points, "m");
      visit("triple", self.triple, "N");
      visit("faces", self.faces, "m");
      visit("inner", self.inner, "");
      visit("rows", self.rows, "");
    }
  };

  Everything
  sample()
  {
    Everything e;
    e.number  = -0.0;
    e.flag    = true;
    e.big     = std::numeric_limits<std::uint64_t>::max();
    e.colour  = Colour::green;
    e.text    = std::string("a\0b", 3);
    e.numbers = {1e-300, std::numeric_limits<double>::infinity(), 0.1};
    e.indices = {0, 7, 4294967295u};
    e.points  = {{1, 2}, {-3, 4.5}};
    e.triple  = {{1, 2, 3}};
    e.faces   = {{{{0, 1}}, {{2, 3}, {4, 5}}}};
    e.inner   = {2.5, {1, 2, 3}};
    e.rows    = {{0.0, Colour::red, 1}, {0.5, Colour::green, 2}};
    return e;
  }

  bool
  same_bits(const double a, const double b)
  {
    return std::memcmp(&a, &b, sizeof(double)) == 0;
  }
} // namespace


TEST(Fields, RoundTripThroughAGroupBitForBit)
{
  const Everything e = sample();
  io::StateGroup   g;
  io::save_fields(g, e);
  // Each field under its own name, of the kind its type asks for.
  EXPECT_EQ(g.reals.at("number").size(), 1u);
  EXPECT_EQ(g.integers.at("colour"), std::vector<std::uint64_t>{1});
  EXPECT_EQ(g.reals.at("points"), (std::vector<double>{1, 2, -3, 4.5}));
  EXPECT_EQ(g.groups.at("faces").reals.at("1").size(), 4u);
  EXPECT_EQ(g.groups.at("inner").reals.at("values").size(), 3u);
  EXPECT_EQ(g.groups.at("rows").reals.at("time"),
            (std::vector<double>{0.0, 0.5}));

  Everything r;
  io::load_fields(g, r, "test");
  EXPECT_TRUE(same_bits(r.number, e.number));
  EXPECT_EQ(r.flag, e.flag);
  EXPECT_EQ(r.big, e.big);
  EXPECT_EQ(r.colour, e.colour);
  EXPECT_EQ(r.text, e.text);
  EXPECT_EQ(r.numbers, e.numbers);
  EXPECT_EQ(r.indices, e.indices);
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_EQ(r.points[1].x, -3);
  EXPECT_EQ(r.triple, e.triple);
  ASSERT_EQ(r.faces[1].size(), 2u);
  EXPECT_EQ(r.faces[1][1].y, 5);
  EXPECT_EQ(r.inner.scale, 2.5);
  EXPECT_EQ(r.inner.values, e.inner.values);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[1].colour, Colour::green);
  EXPECT_EQ(r.rows[1].count, 2u);
}


TEST(Fields, AMissingOrMalformedFieldIsNamed)
{
  io::StateGroup g;
  io::save_fields(g, sample());
  const auto message = [](const io::StateGroup &group) {
    try
      {
        Everything r;
        io::load_fields(group, r, "checkpoint 'c.h5': run");
      }
    catch (const dem::Error &e)
      {
        return std::string(e.what());
      }
    return std::string();
  };
  {
    io::StateGroup missing = g;
    missing.groups.at("inner").reals.erase("scale");
    const std::string m = message(missing);
    EXPECT_NE(m.find("c.h5"), std::string::npos) << m;
    EXPECT_NE(m.find("inner"), std::string::npos) << m;
    EXPECT_NE(m.find("'scale' is missing"), std::string::npos) << m;
  }
  {
    io::StateGroup wrong = g;
    wrong.reals.at("triple").push_back(4);
    EXPECT_NE(message(wrong).find("'triple' has 4 values, not 3"),
              std::string::npos)
      << message(wrong);
  }
  {
    io::StateGroup wrong = g;
    wrong.groups.at("rows").integers.at("count").pop_back();
    EXPECT_NE(message(wrong).find("'count' has 1 rows"), std::string::npos)
      << message(wrong);
  }
  {
    io::StateGroup wrong = g;
    wrong.reals.at("number").push_back(1);
    EXPECT_NE(message(wrong).find("'number' is not one number"),
              std::string::npos)
      << message(wrong);
  }
}


TEST(Fields, CsvHeaderAndRowsFollowTheTable)
{
  std::ostringstream out;
  out.precision(17);
  io::write_csv_header<Row>(out);
  io::write_csv_row(out, Row{0.1, Colour::green, 3});
  EXPECT_EQ(out.str(), "time,colour,count\n0.10000000000000001,green,3\n");
  EXPECT_EQ(io::field_names<Row>(),
            (std::vector<std::string>{"time", "colour", "count"}));
}


TEST(Fields, PackAndUnpackForMpi)
{
  const Row           row{-2.5, Colour::green, 12};
  std::vector<double> packed;
  io::pack(row, packed);
  io::pack(row, packed);
  EXPECT_EQ(io::packed_size<Row>(), 3u);
  ASSERT_EQ(packed.size(), 6u);
  Row           back;
  const double *next = io::unpack(packed.data() + 3, back);
  EXPECT_EQ(next, packed.data() + 6);
  EXPECT_EQ(back.time, -2.5);
  EXPECT_EQ(back.colour, Colour::green);
  EXPECT_EQ(back.count, 12u);
}


TEST(Fields, HistoryTableOfRows)
{
  const io::HistoryTable table =
    io::table_of(std::vector<Row>{{0, Colour::red, 1}, {1, Colour::green, 2}});
  EXPECT_EQ(table.names, (std::vector<std::string>{"time", "count"}));
  EXPECT_EQ(table.text_names, std::vector<std::string>{"colour"});
  EXPECT_EQ(table.column("count"), (std::vector<double>{1, 2}));
  EXPECT_EQ(table.text_columns[0], (std::vector<std::string>{"red", "green"}));
}


TEST(JsonWriter, NestedAndInlineObjects)
{
  std::ostringstream out;
  {
    io::JsonWriter json(out);
    json.text("model", "hardin-drnevich")
      .number("E_max", 2.5e7)
      .number("bad", std::numeric_limits<double>::quiet_NaN())
      .integer("n_points", 6)
      .boolean("valid", false)
      .numbers("values", {0.1, 2})
      .texts("warnings", {"a \"quote\"", "b"});
    json.begin_object("build").text("compiler", "GNU").end_object();
    json.inline_object("units").text("E_max", "Pa").text("a", "1/Pa");
    json.end();
  }
  EXPECT_EQ(out.str(),
            "{\n"
            "  \"model\": \"hardin-drnevich\",\n"
            "  \"E_max\": 25000000,\n"
            "  \"bad\": null,\n"
            "  \"n_points\": 6,\n"
            "  \"valid\": false,\n"
            "  \"values\": [0.10000000000000001, 2],\n"
            "  \"warnings\": [\"a \\\"quote\\\"\", \"b\"],\n"
            "  \"build\": {\n"
            "    \"compiler\": \"GNU\"\n"
            "  },\n"
            "  \"units\": {\"E_max\": \"Pa\", \"a\": \"1/Pa\"}\n"
            "}\n");
}
